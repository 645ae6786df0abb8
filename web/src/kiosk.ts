// The kiosk where people order: pick or type an item of the domain's catalogue (read from
// GET /api/v1/domain after sign-in), order it with the kiosk's token, then watch the order and
// the robot's face until it is delivered or has failed, in plain words. Nothing here names an
// item: each button's colour and icon come from the item's category.
import "./common.css";
import "./kiosk.css";
import { ApiError, call, type Order } from "./api";
import { $, clear, h, s } from "./dom";
import {
  category_look,
  type DomainItem,
  type DomainView,
  in_words,
  label_of,
  type Shape,
  typed_item,
  unknown_item_message,
} from "./domain";
import { Face } from "./face";
import { forget_token, load_token, save_token } from "./tokens";

// What an order's status means to the person waiting, whatever the item and wherever it is.
const STATUS_WORDS: Record<string, { title: string; detail: (item: string) => string; step: number }> = {
  accepted: { title: "Order received", detail: (i) => `The robot will set off for your ${i} in a moment.`, step: 0 },
  in_progress: {
    title: "On its way",
    detail: (i) =>
      `The robot is fetching your ${i}. If it is not where it should be, the robot will work out where it went.`,
    step: 1,
  },
  delivered: { title: "Here you are!", detail: (i) => `The robot has brought your ${i}. Enjoy!`, step: 2 },
  failed: {
    title: "Sorry",
    detail: (i) => `The robot could not bring your ${i}. A member of staff will help you.`,
    step: 2,
  },
};

const FINAL = new Set(["delivered", "failed"]);
const ORDER_KEY = "situate.kiosk_order";
const NOT_ACCEPTED = "This kiosk's token is not accepted. Staff: enter it again.";

let token = load_token("kiosk");
let poll: number | undefined;
let catalogue: DomainItem[] = [];
const app = $("#app");
const face = new Face(260);

// ---- Icons: generic package shapes, picked and coloured by the item's category -------------

const svg = (...children: SVGElement[]) =>
  s("svg", { viewBox: "0 0 64 64", class: "icon", "aria-hidden": "true" }, ...children);
const label_band = (y: number, height: number) =>
  s("rect", { x: 18, y, width: 28, height, fill: "#fff", opacity: 0.85 });

const SHAPE_ICONS: Record<Shape, (c: string) => SVGElement> = {
  can: (c) =>
    svg(
      s("rect", { x: 18, y: 10, width: 28, height: 46, rx: 6, fill: c }),
      label_band(24, 12),
      s("rect", { x: 22, y: 6, width: 20, height: 5, rx: 2, fill: "#c9d1e6" }),
    ),
  bottle: (c) =>
    svg(
      s("path", { d: "M27 6h10v12l6 8v30a4 4 0 0 1-4 4H25a4 4 0 0 1-4-4V26l6-8z", fill: c }),
      s("rect", { x: 23, y: 32, width: 18, height: 12, fill: "#fff", opacity: 0.85 }),
    ),
  bowl: (c) =>
    svg(
      s("path", { d: "M8 30h48a24 20 0 0 1-48 0z", fill: c }),
      s("path", {
        d: "M24 22c-3-4 3-6 0-12M34 22c-3-4 3-6 0-12M44 22c-3-4 3-6 0-12",
        stroke: "#c9d1e6",
        "stroke-width": 3,
        fill: "none",
        "stroke-linecap": "round",
      }),
    ),
  box: (c) =>
    svg(
      s("rect", { x: 14, y: 8, width: 36, height: 50, rx: 3, fill: c }),
      s("circle", { cx: 32, cy: 34, r: 10, fill: "#fff", opacity: 0.85 }),
    ),
  disc: (c) =>
    svg(
      s("circle", { cx: 32, cy: 32, r: 24, fill: c }),
      ...[
        [24, 24],
        [40, 26],
        [30, 40],
        [42, 40],
        [20, 36],
      ].map(([x, y]) => s("circle", { cx: x, cy: y, r: 3, fill: "#1b2236", opacity: 0.55 })),
    ),
  jar: (c) =>
    svg(
      s("rect", { x: 20, y: 6, width: 24, height: 8, rx: 2, fill: "#c9d1e6" }),
      s("rect", { x: 16, y: 14, width: 32, height: 44, rx: 8, fill: c }),
      label_band(28, 14),
    ),
};

function icon_of(item: DomainItem): SVGElement {
  const look = category_look(item.category);
  return SHAPE_ICONS[look.shape](look.colour);
}
function icon_bag(): SVGElement {
  return svg(
    s("path", { d: "M14 22h36l-3 34H17z", fill: "#7aa2ff" }),
    s("path", { d: "M24 22v-6a8 8 0 0 1 16 0v6", stroke: "#7aa2ff", "stroke-width": 4, fill: "none" }),
  );
}

// ---- Set-up by staff ----------------------------------------------------------------------

function show_setup(message = ""): void {
  const input = h("input", {
    type: "password",
    placeholder: "kiosk token",
    "aria-label": "kiosk token",
    autocomplete: "off",
    required: true,
  });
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
          void start();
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

// ---- The catalogue --------------------------------------------------------------------------

// Reads the domain once the kiosk has a token; a server that cannot be reached is tried again.
async function start(): Promise<void> {
  window.clearTimeout(poll);
  try {
    const d = await call<DomainView>(token, "GET", "/api/v1/domain");
    catalogue = d.catalogue ?? [];
  } catch (err) {
    if (err instanceof ApiError && (err.status === 401 || err.status === 403)) return show_setup(NOT_ACCEPTED);
    clear(
      app,
      h(
        "div",
        { class: "menu waiting" },
        h("h1", null, "One moment…"),
        h("p", { class: "lead" }, "The robot's server cannot be reached right now. This page tries again by itself."),
      ),
    );
    poll = window.setTimeout(() => void start(), 2000);
    return;
  }
  void resume();
}

// ---- Ordering --------------------------------------------------------------------------------

function show_menu(message = ""): void {
  window.clearTimeout(poll);
  const error = h("p", { class: "error", role: "alert" }, message);
  const foot = h(
    "footer",
    { class: "kiosk-foot" },
    h(
      "button",
      {
        type: "button",
        class: "ghost",
        onclick: () => {
          forget_token("kiosk");
          token = "";
          show_setup();
        },
      },
      "Staff: change kiosk token",
    ),
  );
  if (!catalogue.length) {
    clear(
      app,
      h(
        "div",
        { class: "menu", "data-catalogue": "empty" },
        h(
          "header",
          { class: "kiosk-head" },
          h("div", { class: "face-small" }, face.root),
          h(
            "div",
            null,
            h("h1", null, "Nothing can be ordered here"),
            h("p", { class: "lead" }, "Please ask a member of staff."),
          ),
        ),
        error,
        foot,
      ),
    );
    face.set("neutral", 0);
    return;
  }
  const example = catalogue[0].label.toLowerCase();
  const typed = h("input", {
    type: "text",
    placeholder: `type an item, e.g. ${example}`,
    "aria-label": "item",
    autocapitalize: "none",
    autocomplete: "off",
    enterkeyhint: "go",
  });
  clear(
    app,
    h(
      "div",
      { class: "menu" },
      h(
        "header",
        { class: "kiosk-head" },
        h("div", { class: "face-small" }, face.root),
        h(
          "div",
          null,
          h("h1", null, "What can we bring you?"),
          h("p", { class: "lead" }, "Tap an item, or type it below. The robot fetches it and brings it to you here."),
        ),
      ),
      h(
        "div",
        { class: "items" },
        catalogue.map((c) =>
          h(
            "button",
            {
              type: "button",
              class: "item",
              "data-item": c.id,
              "data-category": c.category,
              style: `--tint:${category_look(c.category).colour}`,
              onclick: () => void order(c.id, error),
            },
            icon_of(c),
            h("span", null, c.label),
          ),
        ),
      ),
      h(
        "form",
        {
          class: "typed",
          onsubmit: (e: Event) => {
            e.preventDefault();
            if (typed.value.trim()) void order(typed_item(typed.value, catalogue), error, typed.value.trim());
          },
        },
        typed,
        h("button", { type: "submit", class: "big" }, "Order"),
      ),
      error,
      foot,
    ),
  );
  face.set("neutral", 0);
}

async function order(item: string, error: HTMLElement, as_typed = item): Promise<void> {
  error.textContent = "";
  try {
    const o = await call<Order>(token, "POST", "/api/v1/orders", { item });
    localStorage.setItem(ORDER_KEY, String(o.id));
    show_order(o);
  } catch (err) {
    if (err instanceof ApiError && err.status === 401) return show_setup(NOT_ACCEPTED);
    if (err instanceof ApiError && err.code === "out_of_stock") {
      const known = catalogue.find((c) => c.id === item);
      error.textContent = `Sorry, we have no ${in_words(known?.label ?? label_of(item))} left right now. Please choose something else.`;
    } else if (err instanceof ApiError && (err.code === "unknown_item" || err.status === 400))
      error.textContent = unknown_item_message(as_typed, catalogue);
    else if (err instanceof ApiError && err.status === 0)
      error.textContent = "The robot's server cannot be reached right now. Please try again in a moment.";
    else error.textContent = `That did not work: ${(err as Error).message}`;
  }
}

function show_order(o: Order): void {
  const words = STATUS_WORDS[o.status] ?? { title: o.status, detail: () => "", step: 1 };
  const known = catalogue.find((c) => c.id === o.item);
  const label = known?.label ?? label_of(o.item);
  const steps = ["Order received", "On its way", o.status === "failed" ? "Could not bring it" : "Delivered"];
  if (o.status === "delivered") face.set("happy", 1);
  else if (o.status === "failed") face.set("sad", 0.8);
  else if (o.status === "in_progress") face.set("neutral", 0.4);
  else face.set("neutral", 0);
  clear(
    app,
    h(
      "div",
      { class: `status status-${o.status}`, "data-status": o.status, "data-order": o.id, "data-item": o.item },
      h("div", { class: "face-big" }, face.root),
      h(
        "div",
        { class: "status-item" },
        known ? icon_of(known) : icon_bag(),
        h("span", null, `Order ${o.id}: ${label}`),
      ),
      h("h1", { class: "status-title" }, words.title),
      h(
        "p",
        { class: "lead status-detail" },
        // Why it failed, in the domain's words (the order's sentence), never the robot's trace.
        o.status === "failed" && o.sentence
          ? `${o.sentence} A member of staff will help you.`
          : words.detail(in_words(label)),
      ),
      o.status === "accepted" && o.queue
        ? h("p", { class: "queue", "data-position": o.queue.position }, queue_words(o.queue))
        : null,
      h(
        "ol",
        { class: "progress" },
        steps.map((t, i) =>
          h(
            "li",
            {
              class:
                i < words.step
                  ? "done"
                  : i === words.step
                    ? o.status === "failed"
                      ? "now failed"
                      : FINAL.has(o.status)
                        ? "done"
                        : "now"
                    : "",
            },
            t,
          ),
        ),
      ),
      FINAL.has(o.status)
        ? h(
            "button",
            {
              type: "button",
              class: "big",
              onclick: () => {
                localStorage.removeItem(ORDER_KEY);
                void start();
              },
            },
            "Order something else",
          )
        : h("p", { class: "muted" }, "This page follows your order by itself."),
    ),
  );
  window.clearTimeout(poll);
  if (!FINAL.has(o.status)) poll = window.setTimeout(() => void follow(o), 700);
}

// Where an order waits, in plain words: "You are third in the queue, about 2 minutes."
function queue_words(q: NonNullable<Order["queue"]>): string {
  const place =
    q.ahead === 0
      ? "You are next"
      : q.ahead === 1
        ? "One order is ahead of yours"
        : `${q.ahead} orders are ahead of yours`;
  const wait = q.estimated_wait_s;
  if (wait === undefined || wait === null || q.ahead === 0) return `${place}.`;
  const minutes = Math.max(1, Math.round(wait / 60));
  return `${place}: about ${minutes} minute${minutes === 1 ? "" : "s"}.`;
}

async function follow(o: Order): Promise<void> {
  try {
    const now = await call<Order>(token, "GET", `/api/v1/orders/${o.id}`);
    if (now.status !== o.status || now.queue?.position !== o.queue?.position) show_order(now);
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
    if (err instanceof ApiError && err.status === 401) return show_setup(NOT_ACCEPTED);
    show_menu();
  }
}

if (token) void start();
else show_setup();
