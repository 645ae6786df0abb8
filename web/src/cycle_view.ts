// One logged inference cycle: what set it off, the three stages' results and scores, and their
// trees with the chosen path. The diagnosis tree is searched backwards from what was seen, so
// its chosen path read from the leaf up is the story in time order.
import type { Tree } from "./api";
import { type CycleSummary, format_us, stage_us } from "./chart";
import { h } from "./dom";
import { format_value, render_tree } from "./tree";

export interface CycleDetail extends CycleSummary {
  emotions?: { emotion: string; intensity: number; reason: string }[];
  observation?: { trigger?: string; unaccounted?: string[] };
  scores?: {
    diagnosis?: { score?: number; route?: number; hypotheses?: number; features?: Record<string, number> };
    decision?: { score?: number; candidates?: { action: string; bonus: number; object: string; rule: string }[] };
    plan?: { cost?: number; probability?: number; time?: number; reward?: number };
  };
  trees?: Record<string, { tree?: Tree; [k: string]: unknown }>;
}

export type Stage = "diagnosis" | "decision" | "planning";
const TITLES: Record<Stage, string> = { diagnosis: "Diagnosis", decision: "Decision making", planning: "Planning" };

// Keeps the nodes of the chosen path and their children (the alternatives at each step).
export function chosen_neighbourhood(tree: Tree): Tree {
  const on_path = new Set(tree.chosen_path);
  const keep = new Set<number>();
  for (const n of tree.nodes) if (on_path.has(n.id) || n.parent === null || on_path.has(n.parent)) keep.add(n.id);
  const nodes = tree.nodes.filter((n) => keep.has(n.id));
  return { ...tree, nodes };
}

const seq = (xs: string[] | undefined, cls = "") =>
  xs?.length
    ? h(
        "ol",
        { class: `actions ${cls}` },
        xs.map((x) => h("li", null, x)),
      )
    : h("span", { class: "muted" }, "none");

export function render_cycle(
  c: CycleDetail,
  stage: Stage,
  whole: boolean,
  tooltip: HTMLElement,
  on_tab: (s: Stage) => void,
  on_whole: (w: boolean) => void,
): HTMLElement {
  const sc = c.scores ?? {};
  const tree = c.trees?.[stage]?.tree;
  const summary = h(
    "div",
    { class: "cycle-summary" },
    h(
      "div",
      { class: "cycle-head" },
      h("span", { class: `pill ${c.ok ? "ok" : "bad"}` }, c.outcome ?? (c.ok ? "ok" : "failed")),
      h("strong", null, `Cycle #${c.id}`),
      h(
        "span",
        { class: "muted" },
        ` · run ${c.run_id}, cycle ${c.number} of the task · in ${c.task ?? "?"}/${c.situation ?? "?"}`,
      ),
    ),
    h("p", { class: "trigger" }, c.trigger ?? c.observation?.trigger ?? ""),
    h(
      "div",
      { class: "stage-grid" },
      h(
        "div",
        { class: "stage-box", "data-stage": "diagnosis" },
        h("h4", null, "Diagnosis ", h("span", { class: "muted" }, "in time order")),
        seq(c.chosen?.diagnosis, "diagnosis"),
        h(
          "div",
          { class: "facts" },
          `score ${format_value("score", sc.diagnosis?.score)} · ${sc.diagnosis?.hypotheses ?? "?"} hypotheses · ${format_us(stage_us(c, "diagnosis"))}`,
        ),
      ),
      h(
        "div",
        { class: "stage-box", "data-stage": "decision" },
        h("h4", null, "Decision"),
        seq(c.chosen?.decision, "decision"),
        h(
          "div",
          { class: "facts" },
          `score ${format_value("score", sc.decision?.score)} · ${(sc.decision?.candidates ?? []).length} candidates · ${format_us(stage_us(c, "decision"))}`,
        ),
      ),
      h(
        "div",
        { class: "stage-box", "data-stage": "planning" },
        h("h4", null, "Plan"),
        seq(c.chosen?.plan, "plan-actions"),
        h(
          "div",
          { class: "facts" },
          `success ${format_value("probability", sc.plan?.probability)} · time ${format_value("time", sc.plan?.time)} · reward ${format_value("reward", sc.plan?.reward)} · ${format_us(stage_us(c, "planning"))}`,
        ),
      ),
    ),
    (c.emotions ?? []).length
      ? h(
          "div",
          { class: "cycle-emotions" },
          (c.emotions ?? []).map((e) =>
            h(
              "span",
              { class: `chip emo-${e.emotion}`, title: e.reason },
              `${e.emotion} ${Math.round(e.intensity * 100)}%`,
            ),
          ),
        )
      : null,
  );
  const tabs = h(
    "div",
    { class: "tabs", role: "tablist" },
    (["diagnosis", "decision", "planning"] as Stage[]).map((st) =>
      h(
        "button",
        {
          class: `tab${st === stage ? " active" : ""}`,
          role: "tab",
          "aria-selected": st === stage ? "true" : "false",
          "data-stage": st,
          onclick: () => on_tab(st),
        },
        TITLES[st],
        h("span", { class: "count" }, String(c.trees?.[st]?.tree?.total_nodes ?? 0)),
      ),
    ),
    h(
      "label",
      { class: "whole" },
      (() => {
        const box = h("input", { type: "checkbox", "data-role": "whole-tree" });
        box.checked = whole;
        box.addEventListener("change", () => on_whole(box.checked));
        return box;
      })(),
      " whole tree",
    ),
  );
  let body: HTMLElement;
  if (!tree?.nodes.length) body = h("div", { class: "muted tree-empty" }, "this stage has no tree in this cycle");
  else body = render_tree(whole ? tree : chosen_neighbourhood(tree), stage, tooltip, stage === "diagnosis");
  return h("div", { class: "cycle-detail", "data-cycle": c.id }, summary, tabs, body);
}
