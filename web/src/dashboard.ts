// The operator dashboard: the robot's face, the task graph, the store, orders and help
// requests, the inference cycle viewer and the controls (emergency stop, reset). Everything
// live from the WebSocket stream; what the stream only hints at is read again over HTTP.
import "./common.css";
import "./dashboard.css";
import { ApiError, call, download, type Emotion, type HelpRecord, type Order, type Where } from "./api";
import { type CycleSummary, render_chart } from "./chart";
import { type CycleDetail, render_cycle, type Stage } from "./cycle_view";
import { $, clear, h } from "./dom";
import { type DomainView, place_ids } from "./domain";
import { Face, is_emotion } from "./face";
import { answer_example, help_answers, help_question } from "./help";
import { render_plan, render_store, type WorldView } from "./store_view";
import { Stream, type StreamEvent, type StreamStatus, stream_url } from "./stream";
import { type TaskDocument, TaskGraph } from "./task_graph";
import { forget_token, load_token, save_token } from "./tokens";

interface State {
  status?: string;
  world?: string;
  run_id?: number;
  emergency_stop?: boolean;
  emotion?: { emotion: string; intensity: number };
  situation?: Where;
  robot?: { at?: string; holding?: Record<string, string>; kind?: string };
  help?: { request_id: number; question: string; reason: string } | null;
  cycles?: number;
  error?: string;
}

const ORDER_WORDS: Record<string, string> = {
  accepted: "accepted",
  in_progress: "on its way",
  delivered: "delivered",
  failed: "failed",
};

let token = load_token("operator");
let stream: Stream | null = null;
let world: WorldView = {};
let domain: DomainView | null = null; // the running domain: the world view's places, the help answers
let cycles: CycleSummary[] = [];
let cycle: CycleDetail | null = null;
let follow_latest = true;
let stage: Stage = "diagnosis";
let whole_tree = false;
let help_shown: number | null = null;
let run_id: number | null = null; // the running run, as the state last said
let last_reason = "";
// The snapshot read over HTTP may be older than the events already shown: it sets the face and
// the current situation only until the stream has said something newer.
let streamed_emotion = false;
let streamed_situation = false;

const app = $("#app");
const tooltip = h("div", { class: "tooltip", role: "tooltip" });
tooltip.hidden = true;
document.body.append(tooltip);

// ---- Layout --------------------------------------------------------------------------------

const face = new Face(200);
const el = {
  conn: h("span", { class: "conn", "data-state": "connecting" }, "connecting"),
  run: h("span", { class: "meta" }),
  estop: h("button", { class: "estop", type: "button", "data-engaged": "false" }, "Emergency stop"),
  // The world to reset to: the running one until the operator types another.
  world_input: h("input", {
    list: "worlds",
    "aria-label": "world to reset to",
    size: 10,
    oninput: () => (el.world_input.dataset.typed = "true"),
  }),
  worlds: h("datalist", { id: "worlds" }),
  reset: h("button", { type: "submit", class: "secondary" }, "Reset"),
  signout: h("button", { type: "button", class: "ghost" }, "Sign out"),
  // The running run as an MCAP recording, for Foxglove (GET /api/v1/runs/{id}/export?format=mcap).
  download: h(
    "button",
    { type: "button", class: "ghost", "data-role": "download-mcap", title: "the run's log as MCAP, for Foxglove" },
    "Download MCAP",
  ),
  emotion_name: h("div", { class: "emotion-name" }, "neutral"),
  intensity: h("div", { class: "meter" }, h("div", { class: "meter-fill" })),
  reason: h("p", { class: "reason", "data-role": "emotion-reason" }, "waiting for the robot"),
  where: h("div", { class: "where" }),
  graph: h("div", { class: "graph", "data-role": "task-graph" }),
  store: h("div", { class: "store-host" }),
  plan: h("div", { class: "plan-host" }),
  activity: h("ol", { class: "activity", "aria-label": "what the robot did" }),
  orders: h("div", { class: "orders" }),
  help_list: h("div", { class: "help-list" }),
  chart: h("div", { class: "chart-host" }),
  cycle_list: h("div", { class: "cycle-list", role: "listbox", "aria-label": "logged cycles" }),
  cycle: h("div", { class: "cycle-host" }, h("div", { class: "muted" }, "no cycle selected")),
  toast: h("div", { class: "toast", role: "status" }),
};

const card = (title: string, cls: string, ...body: (Node | string | null)[]) =>
  h("section", { class: `card ${cls}` }, h("h2", null, title), ...body);

function layout(): void {
  clear(
    app,
    h(
      "header",
      { class: "topbar" },
      h(
        "div",
        { class: "brand" },
        h("span", { class: "logo" }, "S"),
        h("span", null, "Situate"),
        h("span", { class: "subtitle" }, "operator"),
      ),
      el.conn,
      el.run,
      h("div", { class: "spacer" }),
      h(
        "form",
        {
          class: "reset-form",
          onsubmit: (e: Event) => {
            e.preventDefault();
            void reset_world();
          },
        },
        el.world_input,
        el.reset,
        el.worlds,
      ),
      el.download,
      el.estop,
      el.signout,
    ),
    h(
      "main",
      { class: "grid" },
      card("Robot", "face-card", h("div", { class: "face-wrap" }, face.root), el.emotion_name, el.intensity, el.reason),
      card("Task", "task-card", el.where, el.graph),
      card("Store", "store-card", el.store, h("h3", null, "Plan"), el.plan),
      card("Orders and help", "orders-card", el.help_list, el.orders, h("h3", null, "Robot activity"), el.activity),
      card("Inference cycles", "cycles-card", el.chart, h("div", { class: "cycles-body" }, el.cycle_list, el.cycle)),
    ),
    el.toast,
  );
}

function toast(text: string, bad = false): void {
  el.toast.textContent = text;
  el.toast.className = `toast show${bad ? " bad" : ""}`;
  window.clearTimeout(Number(el.toast.dataset.timer));
  el.toast.dataset.timer = String(window.setTimeout(() => (el.toast.className = "toast"), 4000));
}

// ---- Sign in -------------------------------------------------------------------------------

function show_login(message = ""): void {
  stream?.close();
  stream = null;
  const input = h("input", {
    type: "password",
    name: "token",
    autocomplete: "current-password",
    placeholder: "operator token",
    "aria-label": "operator token",
    required: true,
  });
  const error = h("p", { class: "error", role: "alert" }, message);
  const submit = async (e: Event) => {
    e.preventDefault();
    const t = input.value.trim();
    if (!t) return;
    try {
      await call(t, "GET", "/api/v1/state");
      token = t;
      save_token("operator", t);
      start();
    } catch (err) {
      error.textContent =
        err instanceof ApiError && err.status === 401
          ? "That token is not known to this server."
          : err instanceof ApiError && err.status === 403
            ? "That is a kiosk token; the dashboard needs an operator token."
            : `Cannot sign in: ${(err as Error).message}`;
    }
  };
  clear(
    app,
    h(
      "div",
      { class: "login" },
      h(
        "form",
        { class: "login-card", onsubmit: submit },
        h("div", { class: "brand big" }, h("span", { class: "logo" }, "S"), h("span", null, "Situate")),
        h("p", null, "Sign in with the operator token to watch and steer the robot."),
        input,
        h("button", { type: "submit" }, "Sign in"),
        error,
        h(
          "p",
          { class: "muted small" },
          "make run prints the development tokens; the token stays in this browser until you sign out.",
        ),
      ),
    ),
  );
  input.focus();
}

// ---- Reading the server ----------------------------------------------------------------------

async function get<T>(path: string): Promise<T | null> {
  try {
    return await call<T>(token, "GET", path);
  } catch (err) {
    if (err instanceof ApiError && (err.status === 401 || err.status === 403)) {
      forget_token("operator");
      show_login("The server no longer knows this token. Sign in again.");
    }
    return null;
  }
}

const pending = new Set<string>();
let refresh_timer: number | undefined;
// Coalesces bursts of events (a run sends dozens in a few milliseconds) into one read each.
function refresh(...what: ("domain" | "state" | "world" | "task" | "orders" | "help" | "cycles")[]): void {
  for (const w of what) pending.add(w);
  window.clearTimeout(refresh_timer);
  refresh_timer = window.setTimeout(run_refresh, 60);
}

async function run_refresh(): Promise<void> {
  const what = new Set(pending);
  pending.clear();
  const jobs: Promise<void>[] = [];
  // The domain first: the world view and the help answers are laid out by its places.
  if (what.has("domain")) {
    const d = await get<DomainView>("/api/v1/domain");
    if (d) {
      domain = d;
      show_world(world);
    }
  }
  if (what.has("state"))
    jobs.push(
      get<State>("/api/v1/state").then((s) => {
        if (s) show_state(s);
      }),
    );
  if (what.has("world"))
    jobs.push(
      get<WorldView>("/api/v1/world").then((w) => {
        if (w) show_world(w);
      }),
    );
  if (what.has("task"))
    jobs.push(
      get<{ task: TaskDocument; current: Where }>("/api/v1/task").then((t) => {
        if (t) show_task(t.task, t.current);
      }),
    );
  if (what.has("orders"))
    jobs.push(
      get<{ orders: Order[] }>("/api/v1/orders?limit=12").then((o) => {
        if (o) show_orders(o.orders);
      }),
    );
  if (what.has("help"))
    jobs.push(
      get<{ help: HelpRecord[] }>("/api/v1/help").then((x) => {
        if (x) show_help(x.help);
      }),
    );
  if (what.has("cycles"))
    jobs.push(
      get<{ cycles: CycleSummary[] }>("/api/v1/cycles?limit=60").then((c) => {
        if (c) show_cycles(c.cycles);
      }),
    );
  await Promise.all(jobs);
}

// ---- Showing it ------------------------------------------------------------------------------

const graph = new TaskGraph(el.graph);

function set_face(emotion: Emotion, intensity: number, reason: string, gesture?: number[]): void {
  face.set(emotion, intensity, gesture);
  el.emotion_name.textContent = emotion;
  el.emotion_name.dataset.emotion = emotion;
  (el.intensity.firstChild as HTMLElement).style.width = `${Math.round(intensity * 100)}%`;
  el.intensity.title = `intensity ${Math.round(intensity * 100)}%`;
  if (reason) {
    last_reason = reason;
    el.reason.textContent = reason;
  }
}

function show_state(s: State): void {
  run_id = typeof s.run_id === "number" ? s.run_id : null;
  el.download.toggleAttribute("disabled", run_id === null);
  el.run.textContent = `run ${s.run_id ?? "?"} · world ${s.world ?? "?"} · ${(s.status ?? "").replaceAll("_", " ")}`;
  if (s.world) {
    if (!el.world_input.dataset.typed) el.world_input.value = s.world;
    if (![...el.worlds.children].some((o) => (o as HTMLOptionElement).value === s.world))
      el.worlds.append(h("option", { value: s.world }));
  }
  const engaged = !!s.emergency_stop;
  el.estop.dataset.engaged = String(engaged);
  el.estop.textContent = engaged ? "Release emergency stop" : "Emergency stop";
  document.body.classList.toggle("stopped", engaged);
  if (!streamed_emotion && s.emotion && is_emotion(s.emotion.emotion) && face.emotion !== s.emotion.emotion)
    set_face(s.emotion.emotion, s.emotion.intensity, last_reason);
  const w = s.situation ?? {};
  clear(
    el.where,
    h("span", { class: "pill mode" }, w.mode ?? "?"),
    h("strong", null, `${w.task ?? "?"} › ${w.situation ?? "?"}`),
    w.cycle ? h("span", { class: "pill cycle" }, `inference cycle ${w.cycle}`) : null,
    h("div", { class: "where-reason" }, w.reason ?? ""),
  );
  if (!streamed_situation && w.task && w.situation) graph.highlight(w.task, w.situation, []);
  clear(el.plan, render_plan(w.plan ?? [], w.plan_step ?? 0, w.cycle ?? 0));
}

function show_world(w: WorldView): void {
  world = w;
  clear(el.store, render_store(w, place_ids(domain)));
}

function show_task(doc: TaskDocument, current: Where): void {
  graph.show(doc);
  if (!streamed_situation && current.task && current.situation) graph.highlight(current.task, current.situation, []);
}

function show_orders(orders: Order[]): void {
  if (!orders.length) {
    clear(el.orders, h("p", { class: "muted" }, "No orders yet. Customers order at the kiosk."));
    return;
  }
  clear(
    el.orders,
    h(
      "table",
      { class: "order-table" },
      h(
        "thead",
        null,
        h(
          "tr",
          null,
          h("th", null, "#"),
          h("th", null, "item"),
          h("th", null, "status"),
          h("th", null, "from"),
          h("th", null, "why"),
        ),
      ),
      h(
        "tbody",
        null,
        orders.map((o) =>
          h(
            "tr",
            { "data-order": o.id, "data-status": o.status },
            h("td", null, String(o.id)),
            h("td", null, o.item),
            h("td", null, h("span", { class: `pill status-${o.status}` }, ORDER_WORDS[o.status] ?? o.status)),
            h("td", { class: "muted" }, o.client_role ?? ""),
            h(
              "td",
              // Why it ended so: the sentence its customer read; the dialogue manager's trace on hover.
              { class: "why", title: o.reason ?? "" },
              (o.status === "delivered" || o.status === "failed" ? o.sentence : undefined) ?? o.reason ?? "",
              o.status === "accepted"
                ? h("button", { type: "button", class: "cancel", onclick: () => void cancel_order(o.id) }, "Cancel")
                : null,
            ),
          ),
        ),
      ),
    ),
  );
}

// The running run's log as an MCAP file (events, cycles, orders, help requests).
async function download_run(): Promise<void> {
  if (run_id === null) return;
  try {
    const name = await download(token, `/api/v1/runs/${run_id}/export?format=mcap`, `situate-run-${run_id}.mcap`);
    toast(`downloaded ${name}: open it in Foxglove`);
  } catch (err) {
    toast(err instanceof ApiError ? err.message : String(err), true);
  }
}

// An operator cancels an order still waiting in the queue (it fails with the reason).
async function cancel_order(id: number): Promise<void> {
  try {
    await call(token, "POST", `/api/v1/orders/${id}/cancel`);
  } catch (err) {
    window.alert(err instanceof ApiError ? err.message : String(err));
  }
  refresh("orders");
}

// How long a help request has waited, and how long it has left before it expires, `elapsed_s`
// after the server said so (the page's clock need not agree with the server's).
function waited_words(x: HelpRecord, elapsed_s: number): string {
  const waited = (typeof x.waited_s === "number" ? x.waited_s : 0) + elapsed_s;
  const left =
    typeof x.expires_in_s === "number" ? `, expires in ${Math.max(0, Math.ceil(x.expires_in_s - elapsed_s))} s` : "";
  return `waiting ${Math.floor(waited)} s${left}`;
}

// The open help requests' waits count on by themselves between refreshes; at expiry the list is
// read again (the request is gone, its order failed).
let help_ticker = 0;
function tick_help(open: HelpRecord[], fetched_at: number): void {
  window.clearInterval(help_ticker);
  if (!open.length) return;
  help_ticker = window.setInterval(() => {
    const elapsed = (Date.now() - fetched_at) / 1000;
    for (const x of open) {
      const span = el.help_list.querySelector(`.help-banner[data-help="${x.id}"] .help-waited`);
      if (span) span.textContent = ` ${waited_words(x, elapsed)} `;
      if (typeof x.expires_in_s === "number" && elapsed > x.expires_in_s + 0.5) {
        window.clearInterval(help_ticker);
        refresh("help", "orders", "state");
      }
    }
  }, 1000);
}

function show_help(list: HelpRecord[]): void {
  const open = list.filter((x) => x.status === "pending");
  clear(
    el.help_list,
    open.map((x) =>
      h(
        "div",
        { class: "help-banner", "data-help": x.id },
        h("strong", null, "The robot asks: "),
        h("code", null, x.question),
        h("span", { class: "muted help-waited" }, ` ${waited_words(x, 0)} `),
        h("button", { type: "button", onclick: () => open_help(x) }, "Answer"),
      ),
    ),
  );
  tick_help(open, Date.now());
  if (open.length && help_shown !== open[0].id) open_help(open[0]);
  if (!open.length) close_help();
}

let dialog: HTMLDialogElement | null = null;

function close_help(): void {
  dialog?.close();
  dialog?.remove();
  dialog = null;
  help_shown = null;
}

function open_help(x: HelpRecord): void {
  close_help();
  help_shown = x.id;
  const choices = help_answers(x.question, world, domain);
  const free = h("input", {
    name: "answer",
    placeholder: answer_example(x.question, domain),
    "aria-label": "answer",
    value: choices[0] ?? "",
  });
  const error = h("p", { class: "error", role: "alert" });
  const send = async (answer: string) => {
    try {
      await call(token, "POST", `/api/v1/help/${x.id}/answer`, { answer });
      toast(`Answered: ${answer}`);
      close_help();
      refresh("help", "state", "world", "orders");
    } catch (err) {
      error.textContent = (err as Error).message;
    }
  };
  dialog = h(
    "dialog",
    { class: "help-dialog", "data-help": x.id },
    h(
      "form",
      {
        method: "dialog",
        onsubmit: (e: Event) => {
          e.preventDefault();
          void send(free.value.trim());
        },
      },
      h("h2", null, "The robot needs help"),
      h("p", { class: "question" }, help_question(x.question, domain), " ", h("code", null, x.question)),
      h("p", { class: "muted" }, x.reason ?? ""),
      h(
        "div",
        { class: "choices" },
        choices.map((c) =>
          h(
            "button",
            {
              type: "button",
              class: c === "give_up" ? "secondary" : "",
              "data-answer": c,
              onclick: () => void send(c),
            },
            c === "give_up" ? "Give up the order" : c,
          ),
        ),
      ),
      h("label", { class: "free" }, "Or type a fact:", free),
      error,
      h(
        "div",
        { class: "dialog-actions" },
        h("button", { type: "button", class: "ghost", onclick: () => close_help() }, "Later"),
        h("button", { type: "submit" }, "Send answer"),
      ),
    ),
  );
  document.body.append(dialog);
  dialog.showModal();
}

function show_cycles(list: CycleSummary[]): void {
  cycles = list;
  const selected = cycle?.id ?? null;
  clear(
    el.chart,
    render_chart(cycles, selected, (id) => void pick_cycle(id, false)),
  );
  clear(
    el.cycle_list,
    cycles.length
      ? cycles.map((c) =>
          h(
            "button",
            {
              type: "button",
              role: "option",
              class: `cycle-item${c.id === selected ? " selected" : ""}`,
              "data-cycle": c.id,
              onclick: () => void pick_cycle(c.id, false),
            },
            h("span", { class: `dot ${c.ok ? "ok" : "bad"}` }),
            h("span", { class: "cycle-id" }, `#${c.id}`),
            h("span", { class: "cycle-sub" }, `run ${c.run_id} · ${c.situation ?? ""}`),
          ),
        )
      : h("p", { class: "muted" }, "No cycles logged yet."),
  );
  if (follow_latest && cycles.length && cycles[0].id !== selected) void pick_cycle(cycles[0].id, true);
}

async function pick_cycle(id: number, latest: boolean): Promise<void> {
  follow_latest = latest || id === cycles[0]?.id;
  const c = await get<CycleDetail>(`/api/v1/cycles/${id}`);
  if (!c) return;
  cycle = c;
  draw_cycle();
  for (const b of el.cycle_list.querySelectorAll<HTMLElement>(".cycle-item"))
    b.classList.toggle("selected", Number(b.dataset.cycle) === id);
  clear(
    el.chart,
    render_chart(cycles, id, (x) => void pick_cycle(x, false)),
  );
}

function draw_cycle(): void {
  if (!cycle) return;
  clear(
    el.cycle,
    render_cycle(
      cycle,
      stage,
      whole_tree,
      tooltip,
      (st) => {
        stage = st;
        draw_cycle();
      },
      (w) => {
        whole_tree = w;
        draw_cycle();
      },
    ),
  );
}

function log_activity(e: StreamEvent): void {
  const p = e.payload as { command?: string; failure?: string; detail?: string };
  const item = h(
    "li",
    { class: p.failure && p.failure !== "none" ? "failure" : "" },
    h("time", null, new Date(e.time_ms).toLocaleTimeString()),
    h("code", null, p.command ?? ""),
    p.detail ? h("span", { class: "muted" }, ` ${p.detail}`) : null,
  );
  el.activity.prepend(item);
  while (el.activity.children.length > 30) el.activity.lastElementChild?.remove();
}

// ---- The stream ------------------------------------------------------------------------------

function on_event(e: StreamEvent): void {
  const p = e.payload;
  switch (e.type) {
    case "emotion":
      streamed_emotion = true;
      if (is_emotion(p.to))
        set_face(
          p.to,
          Number(p.intensity ?? 0),
          String(p.reason ?? ""),
          Array.isArray(p.gesture) ? (p.gesture as number[]) : undefined,
        );
      break;
    case "situation":
      streamed_situation = true;
      if (typeof p.task === "string" && typeof p.situation === "string") graph.highlight(p.task, p.situation, []);
      refresh("state");
      break;
    case "cycle":
      refresh("cycles", "state");
      break;
    case "order":
      refresh("orders");
      break;
    case "help":
      refresh("help", "state");
      break;
    case "robot":
      log_activity(e);
      refresh("state", "world");
      break;
  }
}

function on_status(s: StreamStatus): void {
  el.conn.dataset.state = s.state;
  el.conn.textContent =
    s.state === "live"
      ? "live"
      : s.state === "connecting"
        ? "connecting…"
        : `offline · retry ${s.attempt} in ${(s.retry_ms / 1000).toFixed(1)} s`;
}

// ---- Controls --------------------------------------------------------------------------------

async function toggle_estop(): Promise<void> {
  const engage = el.estop.dataset.engaged !== "true";
  try {
    await call(token, "POST", "/api/v1/emergency-stop", { engaged: engage });
    toast(engage ? "Emergency stop engaged: the robot stands still." : "Emergency stop released.", engage);
    refresh("state");
  } catch (err) {
    toast((err as Error).message, true);
  }
}

async function reset_world(): Promise<void> {
  const typed = el.world_input.value.trim();
  try {
    // Nothing typed: the server's default world.
    const r = await call<{ world: string }>(token, "POST", "/api/v1/reset", typed ? { world: typed } : {});
    delete el.world_input.dataset.typed;
    toast(`Reset to the world ${r.world}.`);
    el.activity.replaceChildren();
    refresh("state", "world", "task", "orders", "help", "cycles");
  } catch (err) {
    toast((err as Error).message, true);
  }
}

function start(): void {
  layout();
  el.estop.addEventListener("click", () => void toggle_estop());
  el.download.addEventListener("click", () => void download_run());
  el.signout.addEventListener("click", () => {
    forget_token("operator");
    token = "";
    show_login();
  });
  stream?.close();
  stream = new Stream(stream_url(location, token), on_event, on_status, () => {
    streamed_emotion = streamed_situation = false;
    refresh("domain", "state", "world", "task", "orders", "help", "cycles"); // a restarted server may run another domain
  });
  refresh("domain", "state", "world", "task", "orders", "help", "cycles");
}

if (token) start();
else show_login();
