// The HTTP API of situate-server (GET /api/v1/openapi.json), with the caller's bearer token.
export class ApiError extends Error {
  constructor(
    readonly status: number,
    readonly code: string,
    message: string,
  ) {
    super(message);
  }
}

export async function call<T>(token: string, method: string, path: string, body?: unknown): Promise<T> {
  const headers: Record<string, string> = { Authorization: `Bearer ${token}` };
  if (body !== undefined) headers["Content-Type"] = "application/json";
  let res: Response;
  try {
    res = await fetch(path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  } catch {
    throw new ApiError(0, "offline", "the server cannot be reached");
  }
  const text = await res.text();
  let json: unknown = null;
  try {
    json = text ? JSON.parse(text) : null;
  } catch {
    throw new ApiError(res.status, "bad_response", `the server answered ${res.status} with something that is not JSON`);
  }
  if (!res.ok) {
    const e = (json as { error?: { code?: string; message?: string } } | null)?.error;
    throw new ApiError(res.status, e?.code ?? "error", e?.message ?? `HTTP ${res.status}`);
  }
  return json as T;
}

// ---- Shapes, as the server sends them -----------------------------------------------------

export type Emotion = "neutral" | "happy" | "surprise" | "sad" | "angry" | "fear";

export interface Where {
  status?: string;
  mode?: string;
  task?: string;
  situation?: string;
  kind?: string;
  stack?: string[];
  reason?: string;
  cycle?: number;
  plan_step?: number;
  plan?: string[];
}

export interface Order {
  id: number;
  item: string;
  status: string;
  reason?: string;
  client_role?: string;
  created_ms?: number;
  updated_ms?: number;
  // While it waits or is served: its place in the queue.
  queue?: { position: number; ahead: number; serving?: boolean; estimated_wait_s?: number | null } | null;
  [k: string]: unknown;
}

export interface HelpRecord {
  id: number;
  request_id?: number;
  status: string;
  question: string;
  reason?: string;
  answer?: string | null;
  task?: string;
  situation?: string;
  waited_s?: number; // how long it has waited for an answer
  expires_in_s?: number; // while pending with a timeout: the time left
  [k: string]: unknown;
}

export interface TreeNode {
  id: number;
  parent: number | null;
  label: string;
  score: number | null;
  complete: boolean;
  chosen: boolean;
  note?: string;
  values?: Record<string, number | null>;
}

export interface Tree {
  nodes: TreeNode[];
  chosen_path: number[];
  total_nodes: number;
  shown_nodes: number;
  truncated: boolean;
}

export interface StageStats {
  nodes_expanded: number;
  nodes_generated: number;
  microseconds: number | null;
  exhausted?: boolean;
  memory_bytes?: number;
}
