// The store as the robot knows it: per location what it believes, what it last saw and (with
// the simulated robot) what is really there; where belief and sight disagree; where the robot
// is and what each arm holds.
import { h } from "./dom";

export interface WorldView {
  believed?: { at: string; item: string }[];
  observed?: { at: string; seen: string[] }[];
  true?: Record<string, string[]> | null;
  robot_at?: string;
  holding?: Record<string, string>;
  world?: string;
}

export interface LocationRow {
  location: string;
  believed: string[];
  observed: string[] | null; // null: never looked
  truth: string[] | null; // null: not known (a real robot)
  missing: string[]; // believed here, not seen when looked
  unexpected: string[]; // seen here, not believed
}

// One row per location, in a stable order: the ones given first (the domain's), then the rest.
export function location_rows(w: WorldView, order: string[] = []): LocationRow[] {
  const names = new Set<string>(order);
  for (const b of w.believed ?? []) names.add(b.at);
  for (const o of w.observed ?? []) names.add(o.at);
  for (const k of Object.keys(w.true ?? {})) names.add(k);
  if (w.robot_at) names.add(w.robot_at);
  const last_seen = new Map<string, string[]>();
  for (const o of w.observed ?? []) last_seen.set(o.at, o.seen); // later observations win
  return [...names].map((location) => {
    const believed = (w.believed ?? []).filter((b) => b.at === location).map((b) => b.item);
    const observed = last_seen.get(location) ?? null;
    return {
      location,
      believed,
      observed,
      truth: w.true ? (w.true[location] ?? []) : null,
      missing: observed ? believed.filter((i) => !observed.includes(i)) : [],
      unexpected: observed ? observed.filter((i) => !believed.includes(i)) : [],
    };
  });
}

const chips = (items: string[] | null, marks: Record<string, string> = {}, empty = "empty") =>
  items === null
    ? h("span", { class: "muted" }, "not looked yet")
    : items.length === 0
      ? h("span", { class: "muted" }, empty)
      : items.map((i) => h("span", { class: `chip ${marks[i] ?? ""}`, title: marks[i] ? `${i}: ${marks[i]}` : i }, i));

export function render_store(w: WorldView, order: string[]): HTMLElement {
  const rows = location_rows(w, order);
  const arms = { right: "", left: "", ...(w.holding ?? {}) };
  return h(
    "div",
    { class: "store" },
    h(
      "div",
      { class: "aisle", "aria-label": "the aisle" },
      rows.map((r) =>
        h(
          "div",
          { class: `spot${r.location === w.robot_at ? " here" : ""}`, "data-location": r.location },
          h("div", { class: "spot-name" }, r.location),
          r.location === w.robot_at ? h("div", { class: "robot-marker", title: "the robot is here" }, "robot") : null,
        ),
      ),
    ),
    h(
      "div",
      { class: "arms" },
      Object.entries(arms).map(([arm, item]) =>
        h("div", { class: `arm${item ? " busy" : ""}`, "data-arm": arm }, h("span", { class: "arm-name" }, `${arm} arm`), h("span", null, item || "free")),
      ),
    ),
    h(
      "table",
      { class: "shelves" },
      h("thead", null, h("tr", null, h("th", null, "location"), h("th", null, "believed"), h("th", null, "last seen"), w.true ? h("th", null, "truly there") : null)),
      h(
        "tbody",
        null,
        rows.map((r) => {
          const bm: Record<string, string> = {};
          for (const i of r.missing) bm[i] = "missing";
          const om: Record<string, string> = {};
          for (const i of r.unexpected) om[i] = "unexpected";
          const disagree = r.missing.length + r.unexpected.length > 0;
          return h(
            "tr",
            { class: disagree ? "disagree" : "", "data-location": r.location },
            h("th", null, r.location, disagree ? h("span", { class: "flag", title: "belief and sight disagree" }, "≠") : null),
            h("td", null, chips(r.believed, bm, "nothing")),
            h("td", null, chips(r.observed, om)),
            w.true ? h("td", null, chips(r.truth)) : null,
          );
        }),
      ),
    ),
  );
}

// The plan of the current inference cycle, step by step: done, now, to do.
export function render_plan(plan: string[], step: number, cycle: number): HTMLElement {
  if (!plan.length) return h("div", { class: "muted plan-empty" }, cycle ? `cycle ${cycle}: no plan to follow` : "no plan: the robot follows its task");
  return h(
    "ol",
    { class: "plan", "aria-label": "plan progress" },
    plan.map((p, i) => h("li", { class: i < step ? "done" : i === step ? "now" : "todo", "data-step": i }, p)),
  );
}
