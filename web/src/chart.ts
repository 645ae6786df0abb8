// Cycle history as a small stacked bar chart (SVG): one bar per logged cycle, oldest on the
// left, diagnosis / decision / planning time stacked. A click selects the cycle.
import { h, s } from "./dom";

export interface CycleSummary {
  id: number;
  number: number;
  run_id: number;
  ok: boolean;
  outcome?: string;
  task?: string;
  situation?: string;
  trigger?: string;
  started_ms?: number;
  timings?: Record<string, { microseconds?: number | null } | number | null | undefined>;
  chosen?: { diagnosis?: string[]; decision?: string[]; plan?: string[] };
}

export const STAGES = ["diagnosis", "decision", "planning"] as const;

export function stage_us(c: CycleSummary, stage: string): number {
  const t = c.timings?.[stage];
  return typeof t === "object" && t && typeof t.microseconds === "number" ? t.microseconds : 0;
}

export function format_us(us: number): string {
  if (us >= 1e6) return `${(us / 1e6).toFixed(2)} s`;
  if (us >= 1e3) return `${(us / 1e3).toFixed(1)} ms`;
  return `${Math.round(us)} µs`;
}

export function render_chart(cycles: CycleSummary[], selected: number | null, pick: (id: number) => void): HTMLElement {
  const list = [...cycles].sort((a, b) => a.id - b.id).slice(-40);
  if (!list.length) return h("div", { class: "muted chart-empty" }, "no cycles yet: the robot has not lost its ground");
  const W = 520;
  const H = 120;
  const top = Math.max(...list.map((c) => STAGES.reduce((a, st) => a + stage_us(c, st), 0)), 1);
  const bw = (W - 40) / Math.max(list.length, 12);
  const bars = list.map((c, i) => {
    let y = H - 18;
    const x = 36 + i * bw;
    const parts = STAGES.map((st) => {
      const hgt = (stage_us(c, st) / top) * (H - 30);
      y -= hgt;
      return s("rect", { class: `bar ${st}`, x: x + 2, y, width: Math.max(2, bw - 4), height: Math.max(0, hgt) });
    });
    const total = STAGES.reduce((a, st) => a + stage_us(c, st), 0);
    const g = s(
      "g",
      {
        class: `bar-group${c.id === selected ? " selected" : ""}${c.ok ? "" : " failed"}`,
        "data-cycle": c.id,
        tabindex: 0,
      },
      s(
        "title",
        null,
        `cycle #${c.id} (run ${c.run_id}, number ${c.number}): ${format_us(total)} — ` +
          STAGES.map((st) => `${st} ${format_us(stage_us(c, st))}`).join(", "),
      ),
      s("rect", { class: "hit", x, y: 4, width: bw, height: H - 8 }),
      ...parts,
      s("text", { class: "bar-label", x: x + bw / 2, y: H - 5, "text-anchor": "middle" }, String(c.id)),
    );
    g.addEventListener("click", () => pick(c.id));
    g.addEventListener("keydown", (e) => {
      if ((e as KeyboardEvent).key === "Enter") pick(c.id);
    });
    return g;
  });
  return h(
    "div",
    { class: "chart" },
    s(
      "svg",
      { viewBox: `0 0 ${W} ${H}`, class: "timings", role: "img", "aria-label": "time per inference cycle" },
      s("text", { class: "axis", x: 2, y: 12 }, format_us(top)),
      s("line", { class: "axis-line", x1: 34, y1: H - 18, x2: W, y2: H - 18 }),
      ...bars,
    ),
    h(
      "div",
      { class: "legend" },
      STAGES.map((st) => h("span", { class: `key ${st}` }, st)),
    ),
  );
}
