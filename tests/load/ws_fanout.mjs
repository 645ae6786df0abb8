#!/usr/bin/env node
// WebSocket fan-out: SUBSCRIBERS clients on /api/v1/stream?token=..., then ROUNDS of the
// paper's run (reset to the paper's world, the assistant's report, a kiosk order for soda, to
// delivered), each producing emotion, situation, cycle, order and robot events. For every event
// on every subscriber: delivery latency = receipt (this machine's wall clock) - the event's
// time_ms (the server's wall clock when it published the event, same machine). Prints
// p50/p99/max over all subscribers and events, events per subscriber, and drops.
//
// usage: node ws_fanout.mjs PORT OPERATOR_TOKEN KIOSK_TOKEN [SUBSCRIBERS=500] [ROUNDS=5]
// (run_load.sh starts the server and calls this). Uses ws from tests/contract's npm package.
// The receiving side is one node process: its own time to take 500 copies of each event is in
// the figure, as it would be for 500 real clients sharing a core.
import { createRequire } from "node:module";
import { fileURLToPath } from "node:url";
import path from "node:path";

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, "../contract/package.json"));
const WebSocket = require("ws");

const [port, operator, kiosk] = process.argv.slice(2, 5);
const subscribers = Number(process.argv[5] || 500);
const rounds = Number(process.argv[6] || 5);
if (!port || !operator || !kiosk) {
  console.error("usage: node ws_fanout.mjs PORT OPERATOR_TOKEN KIOSK_TOKEN [SUBSCRIBERS] [ROUNDS]");
  process.exit(2);
}
const base = `http://127.0.0.1:${port}`;

// The wall clock in milliseconds with sub-millisecond resolution.
const nowMs = () => performance.timeOrigin + performance.now();

async function api(method, url, token, body) {
  const r = await fetch(base + url, {
    method,
    headers: { Authorization: `Bearer ${token}`, ...(body ? { "Content-Type": "application/json" } : {}) },
    body: body ? JSON.stringify(body) : undefined,
  });
  return { status: r.status, json: await r.json() };
}

const latencies = [];   // every (subscriber, event) delivery, ms
const byType = {};
const bytesByType = {};  // on subscriber 0
const counts = new Array(subscribers).fill(0);
let closed = 0;
const closeReasons = new Map();
let measuring = false;
let watch = null;  // (event) => void, on subscriber 0 only

function open(i) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(`ws://127.0.0.1:${port}/api/v1/stream?token=${operator}`, { perMessageDeflate: false });
    ws.on("open", () => resolve(ws));
    ws.on("error", reject);
    ws.on("message", (data) => {
      const t = nowMs();
      if (!measuring) return;
      const text = data.toString();
      // Top-level keys come sorted (payload, run_id, time_ms, type): the last time_ms is the event's.
      const k = text.lastIndexOf('"time_ms":');
      const sent = parseInt(text.slice(k + 10), 10);
      latencies.push(t - sent);
      const type = text.slice(text.lastIndexOf('"type":"') + 8).split('"', 1)[0];
      (byType[type] ||= []).push(t - sent);
      if (i === 0) bytesByType[type] = (bytesByType[type] || 0) + text.length;
      counts[i]++;
      if (i === 0 && watch) watch(text);
    });
    ws.on("close", (code, reason) => {
      closed++;
      const key = `${code} ${reason}`;
      closeReasons.set(key, (closeReasons.get(key) || 0) + 1);
    });
  });
}

function waitFor(pred, seconds) {
  return new Promise((resolve) => {
    const timer = setTimeout(() => { watch = null; resolve(false); }, seconds * 1000);
    watch = (text) => {
      if (pred(text)) { clearTimeout(timer); watch = null; resolve(true); }
    };
  });
}

const sockets = [];
const t0 = nowMs();
for (let i = 0; i < subscribers; i += 50) {
  const batch = [];
  for (let j = i; j < Math.min(i + 50, subscribers); j++) batch.push(open(j));
  sockets.push(...(await Promise.all(batch)));
}
console.log(`${sockets.length} subscribers open in ${(nowMs() - t0).toFixed(0)} ms`);

measuring = true;
const runStart = nowMs();
const cpuStart = process.cpuUsage();
let delivered = 0;
for (let r = 0; r < rounds; r++) {
  const reset = await api("POST", "/api/v1/reset", operator, { world: "paper" });
  if (reset.status !== 202) throw new Error(`reset: ${reset.status}`);
  await new Promise((res) => setTimeout(res, 500));  // the simulator restarts on the world
  await api("POST", "/api/v1/reports", operator, {
    placed: [{ item: "soda", location: "shelf1" }, { item: "beer", location: "shelf1" },
      { item: "soup", location: "shelf2" }, { item: "biscuits", location: "shelf3" }],
  });
  const order = await api("POST", "/api/v1/orders", kiosk, { item: "soda" });
  if (order.status !== 202) throw new Error(`order: ${order.status}`);
  const id = String(order.json.id);
  const done = await waitFor((text) => text.includes('"type":"order"') && text.includes(`"order_id":"${id}"`) &&
    /"status":"(delivered|failed)"/.test(text), 60);
  if (done) delivered++;
}
await new Promise((res) => setTimeout(res, 1000));  // the last events reach every subscriber
measuring = false;
const seconds = (nowMs() - runStart) / 1000;
const cpu = process.cpuUsage(cpuStart);

latencies.sort((a, b) => a - b);
const q = (p) => latencies[Math.min(latencies.length - 1, Math.floor(p * latencies.length))];
const perSub = [...counts].sort((a, b) => a - b);
console.log(`rounds: ${rounds}, orders delivered: ${delivered}, ${seconds.toFixed(1)} s`);
console.log(`this client's CPU: ${((cpu.user + cpu.system) / 1e6).toFixed(2)} s (user ${(cpu.user / 1e6).toFixed(2)}, system ${(cpu.system / 1e6).toFixed(2)})`);
console.log(`events per subscriber: min ${perSub[0]}, max ${perSub[perSub.length - 1]}`);
console.log(`deliveries measured: ${latencies.length}`);
console.log(`latency ms: p50 ${q(0.5).toFixed(2)}, p90 ${q(0.9).toFixed(2)}, p99 ${q(0.99).toFixed(2)}, ` +
  `max ${latencies[latencies.length - 1].toFixed(2)}`);
for (const [type, l] of Object.entries(byType).sort()) {
  l.sort((a, b) => a - b);
  console.log(`  ${type}: ${l.length / subscribers} per subscriber, ${(bytesByType[type] / 1024).toFixed(1)} KiB, p50 ${l[Math.floor(l.length / 2)].toFixed(2)}, ` +
    `p99 ${l[Math.min(l.length - 1, Math.floor(0.99 * l.length))].toFixed(2)}, max ${l[l.length - 1].toFixed(2)} ms`);
}
console.log(`subscribers closed by the server: ${closed}` +
  (closed ? ` (${[...closeReasons].map(([k, v]) => `${v}x ${k}`).join(", ")})` : ""));
for (const ws of sockets) ws.close();
setTimeout(() => process.exit(0), 500);
