// The world as the robot knows it: per place what it believes, what it last saw and (with the
// simulated robot) what is really there; where belief and sight disagree; where the robot is
// and what each arm holds; and the world's facts (puddle(door)) when the world has them. The
// places are the domain's (GET /api/v1/domain), in its order.
import type { components } from "./api_types";
import { h } from "./dom";

// GET /api/v1/world, as the OpenAPI document has it (src/api_types.ts, generated). The views
// below take any part of it: what is not there is not shown.
export type WorldView = Partial<components["schemas"]["World"]>;

export interface LocationRow {
  location: string;
  believed: string[];
  observed: string[] | null; // null: never looked
  truth: string[] | null; // null: not known (a real robot)
  missing: string[]; // believed here, not seen when looked
  unexpected: string[]; // seen here, not believed
  facts: string[]; // facts of any list that name this place, e.g. puddle(door) for door
}

// The arguments of a term, at its top level: "at(a,f(b,c))" -> ["a", "f(b,c)"]; none for an atom.
export function term_args(term: string): string[] {
  const open = term.indexOf("(");
  if (open < 0 || !term.endsWith(")")) return [];
  const args: string[] = [];
  let depth = 0;
  let start = open + 1;
  for (let i = start; i < term.length - 1; i++) {
    const c = term[i];
    if (c === "(" || c === "[") depth++;
    else if (c === ")" || c === "]") depth--;
    else if (c === "," && depth === 0) {
      args.push(term.slice(start, i).trim());
      start = i + 1;
    }
  }
  args.push(term.slice(start, term.length - 1).trim());
  return args.filter((a) => a.length > 0);
}

export interface FactList {
  key: "believed_facts" | "true_facts";
  title: string;
  facts: string[];
  marks: Record<string, string>; // fact -> why it is marked
}

// The fact lists the world carries, in a fixed order; a believed fact that is not true, and a
// true fact the robot does not believe, are marked when both lists are there.
export function fact_lists(w: WorldView): FactList[] {
  const out: FactList[] = [];
  const believed = Array.isArray(w.believed_facts) ? w.believed_facts : null;
  const truth = Array.isArray(w.true_facts) ? w.true_facts : null;
  if (believed) {
    const marks: Record<string, string> = {};
    if (truth) for (const f of believed) if (!truth.includes(f)) marks[f] = "missing";
    out.push({ key: "believed_facts", title: "believed facts", facts: believed, marks });
  }
  if (truth) {
    const marks: Record<string, string> = {};
    if (believed) for (const f of truth) if (!believed.includes(f)) marks[f] = "unexpected";
    out.push({ key: "true_facts", title: "true facts", facts: truth, marks });
  }
  return out;
}

// One row per place, in a stable order: the ones given first (the domain's), then the rest.
export function location_rows(w: WorldView, order: string[] = []): LocationRow[] {
  const names = new Set<string>(order);
  for (const b of w.believed ?? []) names.add(b.at);
  for (const o of w.observed ?? []) if (o.at) names.add(o.at);
  for (const k of Object.keys(w.true ?? {})) names.add(k);
  if (w.robot_at) names.add(w.robot_at);
  const last_seen = new Map<string, string[]>();
  for (const o of w.observed ?? []) if (o.at) last_seen.set(o.at, o.seen); // later observations win
  const all_facts = [...new Set(fact_lists(w).flatMap((l) => l.facts))];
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
      facts: all_facts.filter((f) => term_args(f).includes(location)),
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
  const lists = fact_lists(w);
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
        h(
          "div",
          { class: `arm${item ? " busy" : ""}`, "data-arm": arm },
          h("span", { class: "arm-name" }, `${arm} arm`),
          h("span", null, item || "free"),
        ),
      ),
    ),
    h(
      "table",
      { class: "places" },
      h(
        "thead",
        null,
        h(
          "tr",
          null,
          h("th", null, "place"),
          h("th", null, "believed"),
          h("th", null, "last seen"),
          w.true ? h("th", null, "truly there") : null,
          lists.length ? h("th", null, "facts") : null,
        ),
      ),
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
            h(
              "th",
              null,
              r.location,
              disagree ? h("span", { class: "flag", title: "belief and sight disagree" }, "≠") : null,
            ),
            h("td", null, chips(r.believed, bm, "nothing")),
            h("td", null, chips(r.observed, om)),
            w.true ? h("td", null, chips(r.truth)) : null,
            lists.length ? h("td", { class: "row-facts" }, chips(r.facts, {}, "")) : null,
          );
        }),
      ),
    ),
    lists.length
      ? h(
          "div",
          { class: "world-facts" },
          lists.map((l) =>
            h(
              "div",
              { class: "fact-list", "data-facts": l.key },
              h("h4", null, l.title),
              h("div", null, chips(l.facts, l.marks, "none")),
            ),
          ),
        )
      : null,
  );
}

// The plan of the current inference cycle, step by step: done, now, to do.
export function render_plan(plan: string[], step: number, cycle: number): HTMLElement {
  if (!plan.length)
    return h(
      "div",
      { class: "muted plan-empty" },
      cycle ? `cycle ${cycle}: no plan to follow` : "no plan: the robot follows its task",
    );
  return h(
    "ol",
    { class: "plan", "aria-label": "plan progress" },
    plan.map((p, i) => h("li", { class: i < step ? "done" : i === step ? "now" : "todo", "data-step": i }, p)),
  );
}
