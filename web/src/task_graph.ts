// The task structure as a graph (Cytoscape.js with the dagre layered layout): each task a box
// of its situations, arcs labelled by their expectation, an embedded situation linked to the
// task it runs. The current situation is highlighted as it moves and the arc taken is marked.
import cytoscape from "cytoscape";
import dagre from "cytoscape-dagre";

cytoscape.use(dagre);

interface ArcSpec {
  expect?: string;
  next?: string;
}
interface SituationSpec {
  id: string;
  kind?: string;
  task?: string;
  arcs?: ArcSpec[];
}
interface TaskSpec {
  id: string;
  initial?: string;
  situations?: SituationSpec[];
}
export interface TaskDocument {
  main?: string;
  tasks?: TaskSpec[];
}

export const node_id = (task: string, situation: string) => `${task}/${situation}`;

// Nodes and edges of the graph: pure, so it is testable without a canvas.
export function task_elements(doc: TaskDocument): cytoscape.ElementDefinition[] {
  const out: cytoscape.ElementDefinition[] = [];
  const initial = new Map<string, string>();
  for (const t of doc.tasks ?? []) if (t.initial) initial.set(t.id, t.initial);
  for (const t of doc.tasks ?? []) {
    out.push({ data: { id: `task:${t.id}`, label: t.id, main: t.id === doc.main ? 1 : 0 }, classes: "task" });
    for (const sit of t.situations ?? []) {
      out.push({
        data: { id: node_id(t.id, sit.id), parent: `task:${t.id}`, label: sit.id, kind: sit.kind ?? "" },
        classes: `situation kind-${sit.kind ?? "none"}${sit.id === t.initial ? " initial" : ""}`,
      });
    }
    for (const sit of t.situations ?? []) {
      (sit.arcs ?? []).forEach((a, i) => {
        if (!a.next) return;
        out.push({
          data: {
            id: `arc:${t.id}/${sit.id}/${i}`,
            source: node_id(t.id, sit.id),
            target: node_id(t.id, a.next),
            label: a.expect ?? "",
          },
          classes: "arc",
        });
      });
      if (sit.kind === "embedded" && sit.task && initial.has(sit.task)) {
        out.push({
          data: {
            id: `embeds:${t.id}/${sit.id}`,
            source: node_id(t.id, sit.id),
            target: node_id(sit.task, initial.get(sit.task)!),
            label: "runs",
          },
          classes: "embeds",
        });
      }
    }
  }
  return out;
}

export class TaskGraph {
  private cy: cytoscape.Core | null = null;
  private last_in_task = new Map<string, string>();
  private shown_doc = "";

  constructor(private readonly container: HTMLElement) {}

  show(doc: TaskDocument): void {
    const key = JSON.stringify(doc);
    if (key === this.shown_doc && this.cy) return;
    this.shown_doc = key;
    this.cy?.destroy();
    this.cy = cytoscape({
      container: this.container,
      elements: task_elements(doc),
      wheelSensitivity: 0.25,
      boxSelectionEnabled: false,
      autoungrabify: true,
      style: [
        {
          selector: "node.task",
          style: {
            label: "data(label)",
            "text-valign": "top",
            "text-halign": "center",
            "font-size": 13,
            "font-weight": 600,
            color: "#9aa7c7",
            "background-color": "#141b2d",
            "background-opacity": 1,
            "border-width": 1,
            "border-color": "#2a3553",
            shape: "round-rectangle",
            padding: "14px",
          },
        },
        {
          selector: "node.situation",
          style: {
            label: "data(label)",
            "text-valign": "center",
            "font-size": 13,
            color: "#dfe6ff",
            width: 88,
            height: 32,
            shape: "round-rectangle",
            "background-color": "#22304f",
            "border-width": 1,
            "border-color": "#3a4b75",
          },
        },
        { selector: "node.kind-final", style: { shape: "ellipse", "border-width": 3, "border-style": "double" } },
        { selector: "node.kind-embedded", style: { "border-style": "dashed", "border-width": 2 } },
        { selector: "node.kind-listening", style: { "background-color": "#27406b" } },
        { selector: "node.initial", style: { "border-color": "#7aa2ff" } },
        {
          selector: "edge",
          style: {
            width: 1.5,
            "curve-style": "bezier",
            "line-color": "#45557e",
            "target-arrow-color": "#45557e",
            "target-arrow-shape": "triangle",
            "arrow-scale": 0.9,
            label: "data(label)",
            "font-size": 10,
            color: "#a3afcc",
            "text-background-color": "#0f1526",
            "text-background-opacity": 0.85,
            "text-background-padding": "2px",
            "text-rotation": "autorotate",
          },
        },
        {
          selector: "edge.embeds",
          style: { "line-style": "dashed", "line-color": "#5d6b92", "target-arrow-color": "#5d6b92" },
        },
        { selector: "node.on-stack", style: { "border-color": "#ffc23d", "border-width": 2 } },
        {
          selector: "node.current",
          style: {
            "background-color": "#ffc23d",
            color: "#1a1300",
            "border-color": "#fff1c7",
            "border-width": 3,
            "font-weight": 700,
          },
        },
        { selector: "edge.trail", style: { "line-color": "#8a6d2a", "target-arrow-color": "#8a6d2a", width: 2.5 } },
        {
          selector: "edge.taken",
          style: {
            "line-color": "#ffc23d",
            "target-arrow-color": "#ffc23d",
            width: 4,
            color: "#ffe39a",
            "font-weight": 700,
          },
        },
      ],
      layout: {
        name: "dagre",
        rankDir: "LR",
        nodeSep: 22,
        rankSep: 46,
        edgeSep: 8,
        padding: 12,
      } as cytoscape.LayoutOptions,
    });
    this.cy.on("layoutstop", () => this.cy?.fit(undefined, 12));
    new ResizeObserver(() => {
      this.cy?.resize();
      this.cy?.fit(undefined, 12);
    }).observe(this.container);
  }

  // The robot is now at `situation` of `task`, inside the tasks of `stack` (outermost first).
  highlight(task: string, situation: string, stack: string[] = []): void {
    this.container.dataset.current = node_id(task, situation);
    const cy = this.cy;
    const prev = this.last_in_task.get(task);
    this.last_in_task.set(task, situation);
    if (!cy) return;
    cy.batch(() => {
      cy.nodes().removeClass("current on-stack");
      for (const frame of stack) {
        const [t, sit] = frame.split("/");
        if (t && sit) cy.getElementById(node_id(t, sit)).addClass("on-stack");
      }
      cy.getElementById(node_id(task, situation)).addClass("current");
      if (prev && prev !== situation) {
        const arcs = cy
          .edges(".arc")
          .filter((e) => e.source().id() === node_id(task, prev) && e.target().id() === node_id(task, situation));
        if (arcs.nonempty()) {
          cy.edges(".taken").removeClass("taken").addClass("trail");
          arcs.addClass("taken");
          this.container.dataset.arc = `${prev} → ${situation}`;
        }
      }
    });
  }
}
