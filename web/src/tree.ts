// One inference tree (diagnosis, decision or planning) as SVG: the root on the left, each depth
// a column, leaves one row each in search order, a parent centred on its children. The chosen
// path is drawn thick; hovering a node shows its score, probability, time and reward.
import type { Tree, TreeNode } from "./api";
import { h, s } from "./dom";

export interface Placed {
  node: TreeNode;
  depth: number;
  row: number; // may be fractional: the middle of its children
}

// Rows and columns for every node. Nodes come parents first (the server numbers them so).
export function layout_tree(nodes: TreeNode[]): { placed: Placed[]; rows: number; depth: number } {
  const children = new Map<number, TreeNode[]>();
  const roots: TreeNode[] = [];
  const by_id = new Map(nodes.map((n) => [n.id, n]));
  for (const n of nodes) {
    if (n.parent === null || !by_id.has(n.parent)) roots.push(n);
    else if (children.has(n.parent)) children.get(n.parent)!.push(n);
    else children.set(n.parent, [n]);
  }
  const placed = new Map<number, Placed>();
  let next_row = 0;
  let max_depth = 0;
  // Iterative post-order: a deep plan must not overflow the call stack.
  for (const root of roots) {
    const stack: { node: TreeNode; depth: number; done: boolean }[] = [{ node: root, depth: 0, done: false }];
    while (stack.length) {
      const top = stack[stack.length - 1];
      const kids = children.get(top.node.id) ?? [];
      if (!top.done && kids.length) {
        top.done = true;
        for (let i = kids.length - 1; i >= 0; --i) stack.push({ node: kids[i], depth: top.depth + 1, done: false });
        continue;
      }
      stack.pop();
      max_depth = Math.max(max_depth, top.depth);
      const row = kids.length ? kids.reduce((a, k) => a + (placed.get(k.id)?.row ?? 0), 0) / kids.length : next_row++;
      placed.set(top.node.id, { node: top.node, depth: top.depth, row });
    }
  }
  return { placed: nodes.map((n) => placed.get(n.id)!).filter(Boolean), rows: next_row, depth: max_depth };
}

export function format_value(key: string, v: number | null | undefined): string {
  if (v === null || v === undefined) return "–";
  if (key === "probability" || key === "success") return `${(v * 100).toFixed(1)} %`;
  if (Math.abs(v) >= 1000 || Number.isInteger(v)) return String(Math.round(v * 1000) / 1000);
  return v.toFixed(3);
}

const COL = 168;
const ROW = 30;
const PAD = 16;

// `backwards`: the tree was searched from the last event to the first (the diagnosis), so its
// chosen path is listed leaf first, in time order.
export function render_tree(tree: Tree, stage: string, tooltip: HTMLElement, backwards = false): HTMLElement {
  const { placed, rows, depth } = layout_tree(tree.nodes);
  const pos = new Map(placed.map((p) => [p.node.id, { x: PAD + p.depth * COL, y: PAD + p.row * ROW + ROW / 2 }]));
  const width = PAD * 2 + depth * COL + 150;
  const height = PAD * 2 + Math.max(1, rows) * ROW;
  const chosen = new Set(tree.chosen_path);
  const edges: SVGElement[] = [];
  const marks: SVGElement[] = [];
  for (const p of placed) {
    const n = p.node;
    const at = pos.get(n.id)!;
    if (n.parent !== null && pos.has(n.parent)) {
      const from = pos.get(n.parent)!;
      const mid = (from.x + 118 + at.x) / 2;
      edges.push(
        s("path", {
          class: `edge${chosen.has(n.id) && chosen.has(n.parent) ? " chosen" : ""}`,
          d: `M${from.x + 118} ${from.y} C${mid} ${from.y} ${mid} ${at.y} ${at.x} ${at.y}`,
        }),
      );
    }
    const on_path = chosen.has(n.id);
    const label = n.label.length > 19 ? `${n.label.slice(0, 18)}…` : n.label;
    const g = s(
      "g",
      {
        class: `node${on_path ? " chosen" : ""}${n.complete ? " complete" : ""}`,
        transform: `translate(${at.x} ${at.y})`,
        "data-label": n.label,
        "data-chosen": on_path ? "true" : "false",
        tabindex: 0,
      },
      s("rect", { x: 0, y: -11, width: 118, height: 22, rx: 6 }),
      s("text", { x: 8, y: 4 }, label),
    );
    const show = () => {
      const rowsOf = Object.entries(n.values ?? {}).map(([k, v]) =>
        h("tr", null, h("th", null, k), h("td", null, format_value(k, v))),
      );
      tooltip.replaceChildren(
        h("div", { class: "tip-title" }, n.label),
        h(
          "table",
          null,
          h("tr", null, h("th", null, "score"), h("td", null, format_value("score", n.score))),
          rowsOf,
          h("tr", null, h("th", null, "complete"), h("td", null, n.complete ? "yes" : "no")),
          h("tr", null, h("th", null, "chosen"), h("td", null, on_path ? "on the chosen path" : "no")),
        ),
      );
      if (n.note) tooltip.append(h("div", { class: "tip-note" }, n.note));
      const r = g.getBoundingClientRect();
      tooltip.style.left = `${Math.min(window.innerWidth - 260, r.right + 8)}px`;
      tooltip.style.top = `${Math.max(8, r.top - 8)}px`;
      tooltip.hidden = false;
    };
    const hide = () => (tooltip.hidden = true);
    g.addEventListener("mouseenter", show);
    g.addEventListener("focus", show);
    g.addEventListener("mouseleave", hide);
    g.addEventListener("blur", hide);
    marks.push(g);
  }
  // The chosen path on top, so its thick edges are not hidden behind others.
  edges.sort((a, b) => Number(a.classList.contains("chosen")) - Number(b.classList.contains("chosen")));
  const svg = s(
    "svg",
    { class: "tree", width, height, viewBox: `0 0 ${width} ${height}`, "data-stage": stage },
    ...edges,
    ...marks,
  );
  const path_labels = tree.chosen_path.map((id) => tree.nodes.find((n) => n.id === id)?.label ?? "?");
  if (backwards) path_labels.reverse();
  return h(
    "div",
    { class: "tree-view", "data-stage": stage },
    h(
      "div",
      { class: "tree-meta" },
      tree.nodes.length < tree.shown_nodes
        ? `${tree.nodes.length} of ${tree.total_nodes} nodes: the chosen path and the alternatives at each step (tick “whole tree” for all)`
        : `${tree.nodes.length} of ${tree.total_nodes} nodes${tree.shown_nodes < tree.total_nodes ? ": the server logs only the first ones and the chosen path" : ""}`,
    ),
    h(
      "div",
      { class: "chosen-row" },
      h("span", { class: "chosen-title" }, backwards ? "chosen path, in time order" : "chosen path"),
      h(
        "ol",
        { class: "chosen-path", "data-stage": stage, "aria-label": `chosen path of the ${stage}` },
        path_labels.map((l) => h("li", null, l)),
      ),
    ),
    h("div", { class: "tree-scroll" }, svg),
  );
}
