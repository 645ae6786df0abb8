// The robot's face as SVG: the paper's five expressions and neutral. An expression is a few
// numbers (brows, eyes, mouth); the intensity scales how far they move from neutral, a change
// is tweened, and the head makes the emotion's gesture with an amplitude set by the intensity.
// The server's gesture is a list of intensities (frames from the old expression to the new);
// the face plays them in turn.
import type { Emotion } from "./api";
import { s } from "./dom";

export const EMOTIONS: Emotion[] = ["neutral", "happy", "surprise", "sad", "angry", "fear"];

export interface FaceParams {
  brow_y: number; // raise (negative) or lower the brows, in px
  brow_tilt: number; // inner ends down (positive, a frown) or up (negative, worry)
  eye_open: number; // 1 = at rest
  pupil: number; // pupil radius
  mouth_curve: number; // +1 smile, -1 frown
  mouth_open: number; // 0 closed, 1 wide open
  mouth_width: number; // 1 = at rest
  blush: number; // 0..1
}

const SHAPES: Record<Emotion, FaceParams> = {
  neutral: {
    brow_y: 0,
    brow_tilt: 0,
    eye_open: 1,
    pupil: 8,
    mouth_curve: 0.15,
    mouth_open: 0,
    mouth_width: 1,
    blush: 0,
  },
  happy: {
    brow_y: -5,
    brow_tilt: -2,
    eye_open: 0.72,
    pupil: 8,
    mouth_curve: 1,
    mouth_open: 0.3,
    mouth_width: 1.2,
    blush: 0.7,
  },
  surprise: {
    brow_y: -16,
    brow_tilt: 0,
    eye_open: 1.4,
    pupil: 5.5,
    mouth_curve: 0,
    mouth_open: 1,
    mouth_width: 0.5,
    blush: 0,
  },
  sad: {
    brow_y: -2,
    brow_tilt: -9,
    eye_open: 0.7,
    pupil: 8,
    mouth_curve: -0.85,
    mouth_open: 0,
    mouth_width: 0.9,
    blush: 0,
  },
  angry: {
    brow_y: 5,
    brow_tilt: 11,
    eye_open: 0.68,
    pupil: 9,
    mouth_curve: -0.55,
    mouth_open: 0.18,
    mouth_width: 0.95,
    blush: 0,
  },
  fear: {
    brow_y: -11,
    brow_tilt: -8,
    eye_open: 1.28,
    pupil: 4.5,
    mouth_curve: -0.35,
    mouth_open: 0.55,
    mouth_width: 0.72,
    blush: 0,
  },
};

export const ACCENT: Record<Emotion, string> = {
  neutral: "#7aa2ff",
  happy: "#3ddc97",
  surprise: "#ffc23d",
  sad: "#5b9cff",
  angry: "#ff5d5d",
  fear: "#b58cff",
};

export function is_emotion(x: unknown): x is Emotion {
  return typeof x === "string" && (EMOTIONS as string[]).includes(x);
}

// The expression of `emotion` at `intensity` (0..1): even a faint one is recognizable, a full
// one goes all the way.
export function face_params(emotion: Emotion, intensity: number): FaceParams {
  const k = 0.35 + 0.65 * Math.min(1, Math.max(0, Number.isFinite(intensity) ? intensity : 0.7));
  return mix(SHAPES.neutral, SHAPES[emotion], emotion === "neutral" ? 1 : k);
}

export function mix(a: FaceParams, b: FaceParams, t: number): FaceParams {
  const out = { ...a };
  for (const key of Object.keys(a) as (keyof FaceParams)[]) out[key] = a[key] + (b[key] - a[key]) * t;
  return out;
}

const ease = (t: number) => (t < 0.5 ? 4 * t * t * t : 1 - (-2 * t + 2) ** 3 / 2);

export class Face {
  readonly root: SVGSVGElement;
  private readonly head: SVGGElement;
  private readonly brows: SVGPathElement[];
  private readonly eyes: SVGEllipseElement[];
  private readonly pupils: SVGCircleElement[];
  private readonly mouth: SVGPathElement;
  private readonly cheeks: SVGCircleElement[];
  private readonly glow: SVGElement[];
  private shown: FaceParams = face_params("neutral", 0);
  private blink = 1;
  private tween = 0;
  private frames: number[] = [];
  private frame_timer: number | undefined;
  emotion: Emotion = "neutral";
  intensity = 0;

  constructor(size = 220) {
    this.brows = [0, 1].map(() => s("path", { class: "brow" }));
    this.eyes = [0, 1].map(() => s("ellipse", { class: "eye" }));
    this.pupils = [0, 1].map(() => s("circle", { class: "pupil" }));
    this.cheeks = [0, 1].map((i) => s("circle", { class: "cheek", cx: i ? 172 : 68, cy: 150, r: 13 }));
    this.mouth = s("path", { class: "mouth" });
    const antenna_light = s("circle", { class: "glow antenna-light", cx: 120, cy: 18, r: 8 });
    const screen_edge = s("rect", { class: "glow screen-edge", x: 40, y: 52, width: 160, height: 148, rx: 34 });
    this.glow = [antenna_light, screen_edge];
    this.head = s(
      "g",
      { class: "head" },
      s("line", { class: "antenna", x1: 120, y1: 26, x2: 120, y2: 44 }),
      antenna_light,
      s("rect", { class: "ear", x: 14, y: 104, width: 18, height: 44, rx: 8 }),
      s("rect", { class: "ear", x: 208, y: 104, width: 18, height: 44, rx: 8 }),
      s("rect", { class: "shell", x: 28, y: 40, width: 184, height: 172, rx: 46 }),
      screen_edge,
      ...this.cheeks,
      ...this.eyes,
      ...this.pupils,
      ...this.brows,
      this.mouth,
    );
    this.root = s(
      "svg",
      {
        class: "face",
        viewBox: "0 0 240 240",
        width: size,
        height: size,
        role: "img",
        "aria-label": "the robot's face: neutral",
        "data-emotion": "neutral",
        "data-intensity": "0",
      },
      this.head,
    );
    this.draw(this.shown);
    this.schedule_blink();
  }

  // Shows `emotion`; `gesture` is the server's list of intensities to play, else one frame.
  set(emotion: Emotion, intensity: number, gesture?: number[]): void {
    const changed = emotion !== this.emotion;
    this.emotion = emotion;
    this.intensity = intensity;
    this.root.dataset.emotion = emotion;
    this.root.dataset.intensity = intensity.toFixed(2);
    this.root.setAttribute("aria-label", `the robot's face: ${emotion}`);
    this.root.style.setProperty("--accent", ACCENT[emotion]);
    this.root.style.setProperty("--amp", String(Math.max(0.25, Math.min(1, intensity))));
    for (const g of this.glow) g.style.fill = g.tagName === "rect" ? "none" : ACCENT[emotion];
    (this.glow[1] as SVGElement).style.stroke = ACCENT[emotion];
    if (changed || (gesture && gesture.length > 1)) this.gesture(emotion);
    window.clearTimeout(this.frame_timer);
    this.frames = gesture && gesture.length > 0 ? [...gesture] : [intensity];
    this.next_frame();
  }

  private next_frame(): void {
    const f = this.frames.shift();
    if (f === undefined) return;
    this.animate_to(face_params(this.emotion, f), this.frames.length ? 140 : 420);
    if (this.frames.length) this.frame_timer = window.setTimeout(() => this.next_frame(), 140);
  }

  // The head's move for the emotion, restarted on every change (CSS keyframes, amplitude --amp).
  private gesture(emotion: Emotion): void {
    this.head.classList.remove(...EMOTIONS.map((e) => `gesture-${e}`));
    void this.head.getBoundingClientRect(); // restart the animation
    this.head.classList.add(`gesture-${emotion}`);
  }

  private animate_to(target: FaceParams, ms: number): void {
    const from = this.shown;
    const start = performance.now();
    const id = ++this.tween;
    const step = (now: number) => {
      if (id !== this.tween) return;
      const t = Math.min(1, (now - start) / ms);
      this.shown = mix(from, target, ease(t));
      this.draw(this.shown);
      if (t < 1) requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  private schedule_blink(): void {
    window.setTimeout(
      () => {
        this.blink = 0.1;
        this.draw(this.shown);
        window.setTimeout(() => {
          this.blink = 1;
          this.draw(this.shown);
          this.schedule_blink();
        }, 130);
      },
      2800 + Math.random() * 3200,
    );
  }

  private draw(p: FaceParams): void {
    const eye_y = 112;
    [86, 154].forEach((x, i) => {
      const dir = i === 0 ? 1 : -1; // inner end of the brow points to the middle
      const y = 80 + p.brow_y;
      const outer = x - dir * 22;
      const inner = x + dir * 20;
      this.brows[i].setAttribute("d", `M${outer} ${y - p.brow_tilt * 0.4} Q${x} ${y - 6} ${inner} ${y + p.brow_tilt}`);
      this.eyes[i].setAttribute("cx", String(x));
      this.eyes[i].setAttribute("cy", String(eye_y));
      this.eyes[i].setAttribute("rx", "19");
      this.eyes[i].setAttribute("ry", String(Math.max(1.5, 19 * p.eye_open * this.blink)));
      this.pupils[i].setAttribute("cx", String(x + dir * 2));
      this.pupils[i].setAttribute("cy", String(eye_y + 1));
      this.pupils[i].setAttribute("r", String(Math.min(p.pupil, Math.max(0.5, 19 * p.eye_open * this.blink - 2))));
    });
    const half = 30 * p.mouth_width;
    const y = 164;
    const lift = p.mouth_curve * 16;
    const open = p.mouth_open * 44;
    // Upper lip: ends lifted by a smile; lower lip: the upper one plus the opening.
    const x1 = 120 - half;
    const x2 = 120 + half;
    const ends = y - lift * 0.6;
    const mid = y + lift * 0.5;
    this.mouth.setAttribute(
      "d",
      `M${x1} ${ends} Q120 ${mid - open * 0.45} ${x2} ${ends} Q120 ${mid + lift * 0.5 + open} ${x1} ${ends} Z`,
    );
    for (const c of this.cheeks) c.style.opacity = String(p.blush);
  }
}
