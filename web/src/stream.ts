// The live event stream (GET /api/v1/stream?token=): one WebSocket that reconnects by itself
// with exponential backoff, so the page comes back after the server restarts.
export interface StreamEvent {
  type: "emotion" | "situation" | "cycle" | "order" | "help" | "robot" | string;
  time_ms: number;
  run_id: number;
  payload: Record<string, unknown>;
}

export type StreamStatus =
  { state: "connecting" } | { state: "live" } | { state: "waiting"; retry_ms: number; attempt: number };

// Delay before reconnect attempt `attempt` (0-based): 0.5 s doubling up to 15 s, with up to
// 20% taken off at random (`jitter` in [0,1)) so many pages do not knock at once.
export function backoff_ms(attempt: number, jitter = 0): number {
  const base = Math.min(15000, 500 * 2 ** Math.min(attempt, 10));
  return Math.round(base * (1 - 0.2 * jitter));
}

export function stream_url(location: { protocol: string; host: string }, token: string): string {
  const scheme = location.protocol === "https:" ? "wss:" : "ws:";
  return `${scheme}//${location.host}/api/v1/stream?token=${encodeURIComponent(token)}`;
}

export class Stream {
  private ws: WebSocket | null = null;
  private attempt = 0;
  private timer: number | undefined;
  private closed = false;

  constructor(
    private readonly url: string,
    private readonly on_event: (e: StreamEvent) => void,
    private readonly on_status: (s: StreamStatus) => void,
    // Called on every (re)connect: what was missed while away must be read again.
    private readonly on_open: () => void,
  ) {
    this.connect();
  }

  close(): void {
    this.closed = true;
    window.clearTimeout(this.timer);
    this.ws?.close();
  }

  private connect(): void {
    if (this.closed) return;
    this.on_status({ state: "connecting" });
    const ws = new WebSocket(this.url);
    this.ws = ws;
    ws.onopen = () => {
      this.attempt = 0;
      this.on_status({ state: "live" });
      this.on_open();
    };
    ws.onmessage = (m) => {
      try {
        this.on_event(JSON.parse(String(m.data)) as StreamEvent);
      } catch (err) {
        console.warn("situate: an event that is not JSON", err);
      }
    };
    ws.onclose = () => {
      if (this.ws !== ws || this.closed) return;
      const retry_ms = backoff_ms(this.attempt, Math.random());
      this.on_status({ state: "waiting", retry_ms, attempt: this.attempt + 1 });
      this.attempt += 1;
      this.timer = window.setTimeout(() => this.connect(), retry_ms);
    };
  }
}
