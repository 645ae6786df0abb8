// The customer kiosk: pick or type an item, order it with the kiosk's token, then watch the
// order and the robot's face until it is delivered or has failed, in plain words.
import "./common.css";
import "./kiosk.css";
import { ApiError, call, type Order } from "./api";
import { $, clear, h, s } from "./dom";
import { Face } from "./face";
import { forget_token, load_token, save_token } from "./tokens";

// What the store carries (inference/domains/supermarket/domain.json); any other name can be typed.
const CATALOGUE: { item: string; name: string; colour: string; icon: () => SVGElement }[] = [
  { item: "soda", name: "Soda", colour: "#ff5d5d", icon: () => icon_can("#ff5d5d") },
  { item: "beer", name: "Beer", colour: "#ffb340", icon: () => icon_bottle("#d98c1f") },
  { item: "soup", name: "Soup", colour: "#ff8a4c", icon: () => icon_bowl("#ff8a4c") },
  { item: "cereal", name: "Cereal", colour: "#f4c542", icon: () => icon_box("#f4c542") },
  { item: "biscuits", name: "Biscuits", colour: "#c98b52", icon: () => icon_biscuit("#c98b52") },
];

export const STATUS_WORDS: Record<string, { title: string; detail: (item: string) => string; step: number }> = {
  accepted: { title: "Order received", detail: (i) => `The robot will set off for your ${i} in a moment.`, step: 0 },
  in_progress: { title: "On its way", detail: (i) => `The robot is fetching your ${i}. If it is not where it should be, the robot will work out where it went.`, step: 1 },
  delivered: { title: "Here you are!", detail: (i) => `Your ${i} is ready at the counter. Enjoy!`, step: 2 },
  failed: { title: "Sorry", detail: (i) => `The robot could not bring your ${i}. A member of staff will help you.`, step: 2 },
};

const FINAL = new Set(["delivered", "failed"]);
const ORDER_KEY = "situate.kiosk_order";

let token = load_token("kiosk");
let poll: number | undefined;
const app = $("#app");
const face = new Face(260);

function icon_can(c: string): SVGElement {
  return s("svg", { viewBox: "0 0 64 64", class: "icon" }, s("rect", { x: 18, y: 10, width: 28, height: 46, rx: 6, fill: c }), s("rect", { x: 18, y: 24, width: 28, height: 12, fill: "#fff", opacity: 0.85 }), s("rect", { x: 22, y: 6, width: 20, height: 5, rx: 2, fill: "#c9d1e6" }));
}
function icon_bottle(c: string): SVGElement {
  return s("svg", { viewBox: "0 0 64 64", class: "icon" }, s("path", { d: "M27 6h10v12l6 8v30a4 4 0 0 1-4 4H25a4 4 0 0 1-4-4V26l6-8z", fill: c }), s("rect", { x: 23, y: 32, width: 18, height: 12, fill: "#fff", opacity: 0.85 }));
}
function icon_bowl(c: string): SVGElement {
  return s("svg", { viewBox: "0 0 64 64", class: "icon" }, s("path", { d: "M8 30h48a24 20 0 0 1-48 0z", fill: c }), s("path", { d: "M24 22c-3-4 3-6 0-12M34 22c-3-4 3-6 0-12M44 22c-3-4 3-6 0-12", stroke: "#c9d1e6", "stroke-width": 3, fill: "none", "stroke-linecap": "round" }));
}
function icon_box(c: string): SVGElement {
  return s("svg", { viewBox: "0 0 64 64", class: "icon" }, s("rect", { x: 14, y: 8, width: 36, height: 50, rx: 3, fill: c }), s("circle", { cx: 32, cy: 34, r: 10, fill: "#fff", opacity: 0.85 }));
}
function icon_biscuit(c: string): SVGElement {
  return s("svg", { viewBox: "0 0 64 64", class: "icon" }, s("circle", { cx: 32, cy: 32, r: 24, fill: c }), ...[[24, 24], [40, 26], [30, 40], [42, 40], [20, 36]].map(([x, y]) => s("circle", { cx: x, cy: y, r: 3, fill: "#6b4423" })));
}
function icon_bag(): SVGElement {
  return s("svg", { viewBox: "0 0 64 64", class: "icon" }, s("path", { d: "M14 22h36l-3 34H17z", fill: "#7aa2ff" }), s("path", { d: "M24 22v-6a8 8 0 0 1 16 0v6", stroke: "#7aa2ff", "stroke-width": 4, fill: "none" }));
}

// ---- Set-up by staff ----------------------------------------------------------------------

function show_setup(message = ""): void {
  const input = h("input", { type: "password", placeholder: "kiosk token", "aria-label": "kiosk token", autocomplete: "off", required: true });
  const error = h("p", { class: "error", role: "alert" }, message);
  clear(
    app,
    h(
      "form",
      {
        class: "setup",
        onsubmit: (e: Event) => {
          e.preventDefault();
          const t = input.value.trim();
          if (!t) return;
          token = t;
          save_token("kiosk", t);
          show_menu();
        },
      },
      h("h1", null, "Set up this kiosk"),
      h("p", null, "Staff: enter the kiosk token once. This screen remembers it."),
      input,
      h("button", { type: "submit", class: "big" }, "Save"),
      error,
    ),
  );
  input.focus();
}

// ---- Ordering --------------------------------------------------------------------------------

function show_menu(message = ""): void {
  window.clearTimeout(poll);
  const typed = h("input", { type: "text", placeholder: "type an item, e.g. soda", "aria-label": "item", autocapitalize: "none", autocomplete: "off", enterkeyhint: "go" });
  const error = h("p", { class: "error", role: "alert" }, message);
  clear(
    app,
    h(
      "div",
      { class: "menu" },
      h("header", { class: "kiosk-head" }, h("div", { class: "face-small" }, face.root), h("div", null, h("h1", null, "What can we bring you?"), h("p", { class: "lead" }, "Tap an item. The robot fetches it from the shelves and brings it here."))),
      h(
        "div",
        { class: "items" },
        CATALOGUE.map((c) =>
          h("button", { type: "button", class: "item", "data-item": c.item, style: `--tint:${c.colour}`, onclick: () => void order(c.item, error) }, c.icon(), h("span", null, c.name)),
        ),
      ),
      h(
        "form",
        {
          class: "typed",
          onsubmit: (e: Event) => {
            e.preventDefault();
            const v = typed.value.trim().toLowerCase();
            if (v) void order(v, error);
          },
        },
        typed,
        h("button", { type: "submit", class: "big" }, "Order"),
      ),
      error,
      h("footer", { class: "kiosk-foot" }, h("button", { type: "button", class: "ghost", onclick: () => (forget_token("kiosk"), (token = ""), show_setup()) }, "Staff: change kiosk token")),
    ),
  );
  face.set("neutral", 0);
}

async function order(item: string, error: HTMLElement): Promise<void> {
  error.textContent = "";
  try {
    const o = await call<Order>(token, "POST", "/api/v1/orders", { item });
    localStorage.setItem(ORDER_KEY, String(o.id));
    show_order(o);
  } catch (err) {
    if (err instanceof ApiError && err.status === 401) return show_setup("This kiosk's token is not accepted. Staff: enter it again.");
    if (err instanceof ApiError && (err.code === "unknown_item" || err.status === 400)) error.textContent = `Sorry, we do not have “${item}”. Pick one of the items above.`;
    else if (err instanceof ApiError && err.status === 0) error.textContent = "The robot's server cannot be reached right now. Please try again in a moment.";
    else error.textContent = `That did not work: ${(err as Error).message}`;
  }
}

function show_order(o: Order): void {
  const words = STATUS_WORDS[o.status] ?? { title: o.status, detail: () => "", step: 1 };
  const known = CATALOGUE.find((c) => c.item === o.item);
  const steps = ["Order received", "On its way", o.status === "failed" ? "Could not bring it" : "Delivered"];
  if (o.status === "delivered") face.set("happy", 1);
  else if (o.status === "failed") face.set("sad", 0.8);
  else if (o.status === "in_progress") face.set("neutral", 0.4);
  else face.set("neutral", 0);
  clear(
    app,
    h(
      "div",
      { class: `status status-${o.status}`, "data-status": o.status, "data-order": o.id },
      h("div", { class: "face-big" }, face.root),
      h("div", { class: "status-item" }, known ? known.icon() : icon_bag(), h("span", null, `Order ${o.id}: ${o.item}`)),
      h("h1", { class: "status-title" }, words.title),
      h("p", { class: "lead status-detail" }, words.detail(o.item)),
      h(
        "ol",
        { class: "progress" },
        steps.map((t, i) => h("li", { class: i < words.step ? "done" : i === words.step ? (o.status === "failed" ? "now failed" : FINAL.has(o.status) ? "done" : "now") : "" }, t)),
      ),
      FINAL.has(o.status)
        ? h("button", { type: "button", class: "big", onclick: () => (localStorage.removeItem(ORDER_KEY), show_menu()) }, "Order something else")
        : h("p", { class: "muted" }, "This page follows your order by itself."),
    ),
  );
  window.clearTimeout(poll);
  if (!FINAL.has(o.status)) poll = window.setTimeout(() => void follow(o), 700);
}

async function follow(o: Order): Promise<void> {
  try {
    const now = await call<Order>(token, "GET", `/api/v1/orders/${o.id}`);
    if (now.status !== o.status) show_order(now);
    else poll = window.setTimeout(() => void follow(now), 700);
  } catch (err) {
    if (err instanceof ApiError && err.status === 404) {
      localStorage.removeItem(ORDER_KEY);
      return show_menu();
    }
    // The server may be restarting: keep the page and try again.
    poll = window.setTimeout(() => void follow(o), 2000);
  }
}

async function resume(): Promise<void> {
  const id = Number(localStorage.getItem(ORDER_KEY));
  if (!id) return show_menu();
  try {
    show_order(await call<Order>(token, "GET", `/api/v1/orders/${id}`));
  } catch (err) {
    localStorage.removeItem(ORDER_KEY);
    if (err instanceof ApiError && err.status === 401) return show_setup("This kiosk's token is not accepted. Staff: enter it again.");
    show_menu();
  }
}

if (token) void resume();
else show_setup();
