// situate-server as a child process for the tests in this folder: started on a free port, its
// first line checked, stdout drained, stopped with SIGTERM (SIGKILL after 15 s).
import { spawn } from "node:child_process";
import path from "node:path";
import readline from "node:readline";

// Runs BIN_DIR/situate-server with `args` in `cwd`, without the token variables of the caller's
// environment; resolves once it prints "listening on http://127.0.0.1:PORT".
export async function startServer(binDir, args, cwd) {
  const env = { ...process.env };
  delete env.SITUATE_OPERATOR_TOKEN;
  delete env.SITUATE_KIOSK_TOKEN;
  const proc = spawn(path.join(binDir, "situate-server"), args, { cwd, env, stdio: ["ignore", "pipe", "pipe"] });
  let stderr = "";
  proc.stderr.on("data", (d) => {
    stderr += d;
  });
  const lines = readline.createInterface({ input: proc.stdout });
  const first = await new Promise((resolve) => {
    const timer = setTimeout(() => resolve(null), 30000);
    lines.once("line", (l) => {
      clearTimeout(timer);
      resolve(l.trim());
    });
    proc.once("exit", () => {
      clearTimeout(timer);
      resolve(null);
    });
    proc.once("error", (e) => {
      stderr += String(e); // cannot start
      clearTimeout(timer);
      resolve(null);
    });
  });
  const m = first && /^listening on http:\/\/127\.0\.0\.1:(\d+)$/.exec(first);
  if (!m) {
    proc.kill("SIGKILL");
    throw new Error(`unexpected first line ${JSON.stringify(first)}; stderr: ${stderr}`);
  }
  lines.on("line", () => {}); // keep stdout drained
  return { proc, port: Number(m[1]), stderr: () => stderr };
}

// SIGTERM, then SIGKILL if it has not exited within 15 s; resolves to the exit code or "killed".
export async function stopServer(s) {
  if (s.proc.exitCode !== null) return s.proc.exitCode;
  const exited = new Promise((r) => s.proc.once("exit", (code) => r(code)));
  s.proc.kill("SIGTERM");
  const code = await Promise.race([exited, new Promise((r) => setTimeout(() => r("timeout"), 15000))]);
  if (code !== "timeout") return code;
  s.proc.kill("SIGKILL");
  await exited;
  return "killed";
}
