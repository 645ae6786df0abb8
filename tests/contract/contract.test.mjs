#!/usr/bin/env node
// The OpenAPI contract, against the real situate-server on 127.0.0.1 with a free port.
//
// usage: node contract.test.mjs BIN_DIR SOURCE_DIR
//
// 1. GET /api/v1/openapi.json is validated as an OpenAPI 3 document by a third-party validator
//    (@seriousme/openapi-schema-validator), and every $ref in it resolves.
// 2. Every endpoint is called, as the kiosk and as the operator, for its success and its error
//    responses (400, 401, 403, 404, 405, 413), over the paper's run (an order to delivered, the
//    cycles list and one cycle with its trees, help, state, world, task, domain, health), and each
//    response body is validated with ajv against the schema the document gives for that path,
//    method and status. A status the document does not list for the operation is a failure;
//    so is a property the schema does not declare (the document must describe the real
//    responses, not merely accept them). The unknown route (404) and the wrong method (405)
//    have no operation of their own; their bodies are checked against the document's Error.
// 3. Every operation of the document was called and one of its success responses validated (the
//    stream's upgrade and /metrics' text excepted: they are not JSON), so an endpoint added to
//    the document and left out here fails.
//
// Needs node and this folder's node_modules (npm ci). Runs situate-server --robot sim, so
// situate-sim runs as its child over DDS: set CYCLONEDDS_URI to the loopback file (ctest does).
import { mkdtempSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { Validator } from "@seriousme/openapi-schema-validator";
import Ajv from "ajv";
import addFormats from "ajv-formats";
import { check, failed, finish, until } from "./checks.mjs";
import { startServer, stopServer } from "./server_process.mjs";

const OPERATOR = "contract-operator-token";
const KIOSK = "contract-kiosk-token";


// ---- The server, on a free port with a temporary config and database.
async function startContractServer(binDir, sourceDir, tmp) {
  const config = {
    listen: { address: "127.0.0.1", port: 0 },
    io_threads: 2,
    tokens: [
      { token: OPERATOR, role: "operator", name: "operator" },
      { token: KIOSK, role: "kiosk", name: "kiosk-1" },
    ],
    allowed_origins: ["http://127.0.0.1"],
    // The 401 checks send many unknown tokens: keep the limiter (429, documented) out of the way.
    limits: { body_bytes: 65536, header_bytes: 8192, request_timeout_ms: 30000, ws_queue: 256, bad_tokens_per_minute: 100000 },
    robot: "sim",
    world: path.join(sourceDir, "robot/sim/worlds/paper.json"),
    domain: path.join(sourceDir, "inference/domains/supermarket/domain.json"),
    task: path.join(sourceDir, "inference/domains/supermarket/task.json"),
    web_root: path.join(sourceDir, "web/dist"),
    step_delay_ms: 100,  // slow enough to freeze the robot mid-order (help, below)
  };
  const configFile = path.join(tmp, "contract.json");
  writeFileSync(configFile, JSON.stringify(config));
  return startServer(binDir, ["--config", configFile, "--port", "0", "--db", path.join(tmp, "contract.db")], tmp);
}

// ---- The document's schemas, compiled by ajv.
class Contract {
  constructor(doc) {
    this.doc = doc;
    // OpenAPI 3.0 schemas are a JSON Schema dialect: `nullable` ajv knows; `example` is an
    // annotation. strict stays on so a misspelt keyword in the document fails here.
    this.ajv = new Ajv({ allErrors: true, strict: true, strictRequired: false, allowUnionTypes: true });
    addFormats(this.ajv);
    this.ajv.addVocabulary(["example"]);
    // Closed copies: every object schema with properties refuses the undeclared ones.
    const closed = Object.fromEntries(Object.entries(structuredClone(doc.components.schemas))
      .map(([name, schema]) => [name, closeObjects(schema)]));
    this.ajv.addSchema(retarget({ definitions: closed }), "components");
    this.cache = new Map();
  }

  pointer(ref) {
    if (!ref.startsWith("#/")) throw new Error(`external $ref ${ref}`);
    return ref.slice(2).split("/").map((p) => p.replace(/~1/g, "/").replace(/~0/g, "~"))
      .reduce((o, k) => (o === undefined ? undefined : o[k]), this.doc);
  }

  // The validator for (template path, method, status), or a string saying why there is none.
  validator(templ, method, status) {
    const key = `${method} ${templ} ${status}`;
    if (this.cache.has(key)) return this.cache.get(key);
    const op = this.doc.paths[templ]?.[method.toLowerCase()];
    let result;
    if (!op) result = `no operation ${method} ${templ} in the document`;
    else {
      let resp = op.responses?.[String(status)] ?? op.responses?.default;
      if (resp && resp.$ref) resp = this.pointer(resp.$ref);
      const schema = resp?.content?.["application/json"]?.schema;
      if (!resp) result = `${method} ${templ} does not list status ${status}`;
      else if (!schema) result = `${method} ${templ} ${status} has no application/json schema`;
      else result = this.compile(schema);
    }
    this.cache.set(key, result);
    return result;
  }

  compile(schema) {
    return this.ajv.compile(retarget(closeObjects(structuredClone(schema))));
  }

  errorValidator() {
    return this.compile({ $ref: "#/components/schemas/Error" });
  }
}

// Refs into the document's components point at the closed copies registered with ajv.
function retarget(schema) {
  return JSON.parse(JSON.stringify(schema).replace(/"\$ref":"#\/components\/schemas\//g,
    '"$ref":"components#/definitions/'));
}

// additionalProperties: false on every object schema that lists properties and says nothing
// about others (oneOf/allOf branches are left open: closing them would make them exclusive).
function closeObjects(s, inComposition = false) {
  if (Array.isArray(s)) return s.map((x) => closeObjects(x, inComposition));
  if (!s || typeof s !== "object") return s;
  for (const [k, v] of Object.entries(s)) {
    if (k === "properties") {
      for (const name of Object.keys(v)) v[name] = closeObjects(v[name]);
    } else if (k === "oneOf" || k === "anyOf" || k === "allOf") {
      s[k] = v.map((x) => closeObjects(x, true));
    } else if (k === "items" || k === "additionalProperties") {
      s[k] = closeObjects(v);
    }
  }
  if (s.properties && !("additionalProperties" in s) && !inComposition) s.additionalProperties = false;
  return s;
}

// ---- Plain HTTP calls.
async function call(port, method, url, { token, body, raw, headers } = {}) {
  const h = { ...(headers || {}) };
  if (token) h.Authorization = `Bearer ${token}`;
  let data;
  if (raw !== undefined) data = raw;
  else if (body !== undefined) data = JSON.stringify(body);
  if (data !== undefined) h["Content-Type"] = "application/json";
  const r = await fetch(`http://127.0.0.1:${port}${url}`, { method, headers: h, body: data });
  const text = await r.text();
  let json;
  try { json = text ? JSON.parse(text) : undefined; } catch { json = undefined; }
  return { status: r.status, json, text, headers: r.headers };
}

function describeErrors(v) {
  return (v.errors || []).slice(0, 12).map((e) => `${e.instancePath || "/"} ${e.message}` +
    (e.params?.additionalProperty ? ` (${e.params.additionalProperty})` : "")).join("; ");
}

// Each operation's statuses whose bodies were validated: "POST /api/v1/orders" -> Set(202, ...).
const validated = new Map();

// One call, checked: the expected status, and the body valid against the document's schema.
async function expect(c, port, method, templ, url, status, opts = {}) {
  const r = await call(port, method, url, opts);
  const who = opts.token === OPERATOR ? "operator" : opts.token === KIOSK ? "kiosk" : opts.token ? "bad token" : "no token";
  const what = `${method} ${url} as ${who}`;
  const allowed = [status].flat();  // one status, or the ones a choice of the server's allows
  check(allowed.includes(r.status), `${what}: status ${allowed.join(" or ")} (got ${r.status}: ${r.text.slice(0, 200)})`);
  const v = opts.undocumented ? c.errorValidator() : c.validator(templ, method, r.status);
  if (typeof v === "string") check(false, `${what}: ${v}`);
  else {
    const ok = r.json !== undefined && v(r.json);
    check(ok, `${what} ${r.status}: body matches the schema: ${describeErrors(v)}`);
    if (ok && templ) {
      const key = `${method} ${templ}`;
      if (!validated.has(key)) validated.set(key, new Set());
      validated.get(key).add(r.status);
    }
  }
  return r;
}

async function run(s) {
  const port = s.port;
  // ---- 1. The document itself.
  const doc = (await call(port, "GET", "/api/v1/openapi.json")).json;
  check(doc && typeof doc === "object", "GET /api/v1/openapi.json is JSON");
  const validator = new Validator();
  const res = await validator.validate(structuredClone(doc));
  check(res.valid, `openapi.json is a valid OpenAPI ${validator.version} document: ${JSON.stringify(res.errors)}`);
  check(String(doc.openapi).startsWith("3."), "the document is OpenAPI 3");
  const refs = JSON.stringify(doc).match(/"\$ref":"[^"]*"/g) || [];
  const c = new Contract(doc);
  check(refs.every((r) => c.pointer(r.slice(8, -1)) !== undefined), "every $ref in the document resolves");
  for (const p of ["/api/v1/health", "/api/v1/state", "/api/v1/robots", "/api/v1/task", "/api/v1/world", "/api/v1/orders",
    "/api/v1/orders/{id}", "/api/v1/reports", "/api/v1/cycles", "/api/v1/cycles/{id}", "/api/v1/help",
    "/api/v1/help/{id}/answer", "/api/v1/reset", "/api/v1/emergency-stop", "/api/v1/stream",
    "/api/v1/openapi.json", "/metrics", "/api/v1/domain", "/api/v1/runs/{id}/export"]) {
    check(p in doc.paths, `the document describes ${p}`);
  }
  // Each operation's response schemas compile.
  for (const [p, item] of Object.entries(doc.paths)) {
    for (const [m, op] of Object.entries(item)) {
      for (const st of Object.keys(op.responses || {})) {
        let v;
        try { v = c.validator(p, m.toUpperCase(), st); } catch (e) { v = `does not compile: ${e.message}`; }
        check(typeof v !== "string" || /no application\/json schema/.test(v), `${m} ${p} ${st}: ${v}`);
      }
    }
  }

  // ---- 2. Public endpoints.
  await expect(c, port, "GET", "/api/v1/health", "/api/v1/health", 200);
  await expect(c, port, "GET", "/api/v1/openapi.json", "/api/v1/openapi.json", 200);
  const metrics = await call(port, "GET", "/metrics");
  check(metrics.status === 200 && (metrics.headers.get("content-type") || "").startsWith("text/plain"),
    "GET /metrics: 200 text/plain as documented");

  // ---- 401 on every protected operation; 403 as the kiosk on the operator's.
  const operatorOnly = [["GET", "/api/v1/state"], ["GET", "/api/v1/robots"], ["GET", "/api/v1/task"], ["GET", "/api/v1/world"],
    ["GET", "/api/v1/cycles"], ["GET", "/api/v1/cycles/{id}"], ["GET", "/api/v1/help"], ["GET", "/api/v1/runs/{id}/export"],
    ["POST", "/api/v1/reports"], ["POST", "/api/v1/help/{id}/answer"], ["POST", "/api/v1/reset"],
    ["POST", "/api/v1/emergency-stop"], ["POST", "/api/v1/orders/{id}/cancel"], ["POST", "/api/v1/cycles/cancel"]];
  const both = [["GET", "/api/v1/orders"], ["POST", "/api/v1/orders"], ["GET", "/api/v1/orders/{id}"], ["GET", "/api/v1/domain"],
    ["POST", "/api/v1/speech"]];
  for (const [m, t] of [...operatorOnly, ...both]) {
    const url = t.replace("{id}", "1");
    const body = m === "POST" ? {} : undefined;
    await expect(c, port, m, t, url, 401, { body });
    await expect(c, port, m, t, url, 401, { body, token: "wrong-token-123" });
  }
  for (const [m, t] of operatorOnly) {
    await expect(c, port, m, t, t.replace("{id}", "1"), 403, { token: KIOSK, body: m === "POST" ? {} : undefined });
  }
  await expect(c, port, "GET", "/api/v1/state", "/api/v1/state", 403,
    { token: OPERATOR, headers: { Origin: "http://evil.example" } });
  await expect(c, port, "GET", "/api/v1/domain", "/api/v1/domain", 403,
    { token: KIOSK, headers: { Origin: "http://evil.example" } });

  // ---- 400, 404, 405, 413.
  await expect(c, port, "POST", "/api/v1/orders", "/api/v1/orders", 400, { token: KIOSK, raw: '{"item": "soda",\n oops}' });
  await expect(c, port, "POST", "/api/v1/orders", "/api/v1/orders", 400, { token: KIOSK, body: { item: 5 } });
  await expect(c, port, "POST", "/api/v1/orders", "/api/v1/orders", 400, { token: KIOSK, body: { item: "caviar" } });
  await expect(c, port, "POST", "/api/v1/orders", "/api/v1/orders", 413,
    { token: KIOSK, raw: `{"item":"${"a".repeat(100000)}"}` });
  await expect(c, port, "POST", "/api/v1/reports", "/api/v1/reports", 413,
    { token: OPERATOR, raw: `{"item":"${"a".repeat(100000)}"}` });
  await expect(c, port, "GET", "/api/v1/orders", "/api/v1/orders?limit=0", 400, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/cycles", "/api/v1/cycles?limit=0", 400, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/help", "/api/v1/help?status=maybe", 400, { token: OPERATOR });
  await expect(c, port, "POST", "/api/v1/reports", "/api/v1/reports", 400,
    { token: OPERATOR, body: { item: "soda", location: "moon" } });
  await expect(c, port, "POST", "/api/v1/help/{id}/answer", "/api/v1/help/1/answer", 400,
    { token: OPERATOR, body: { answer: "at(X,shelf3)" } });
  await expect(c, port, "POST", "/api/v1/reset", "/api/v1/reset", 400, { token: OPERATOR, body: { world: 7 } });
  await expect(c, port, "POST", "/api/v1/emergency-stop", "/api/v1/emergency-stop", 400,
    { token: OPERATOR, body: { engaged: "yes" } });
  await expect(c, port, "GET", "/api/v1/cycles/{id}", "/api/v1/cycles/999999", 404, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/runs/{id}/export", "/api/v1/runs/999999/export?format=mcap", 404, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/runs/{id}/export", "/api/v1/runs/1/export?format=xml", 400, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/orders/{id}", "/api/v1/orders/999999", 404, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/orders/{id}", "/api/v1/orders/999999", 404, { token: KIOSK });
  await expect(c, port, "POST", "/api/v1/help/{id}/answer", "/api/v1/help/999999/answer", 404,
    { token: OPERATOR, body: { answer: "give_up" } });
  await expect(c, port, "POST", "/api/v1/reset", "/api/v1/reset", 404, { token: OPERATOR, body: { world: "atlantis" } });
  const notFound = await expect(c, port, "GET", null, "/api/v1/nothing", 404, { token: OPERATOR, undocumented: true });
  check(notFound.json?.error?.code === "not_found", "unknown route: code not_found");
  const wrong = await expect(c, port, "DELETE", null, "/api/v1/orders", 405, { token: OPERATOR, undocumented: true });
  const allow = (wrong.headers.get("allow") || "").split(/,\s*/).map((x) => x.toLowerCase()).sort();
  check(JSON.stringify(allow) === JSON.stringify(Object.keys(doc.paths["/api/v1/orders"]).sort()),
    `405's Allow (${allow}) names the methods the document gives /api/v1/orders`);
  await expect(c, port, "GET", "/api/v1/stream", "/api/v1/stream", 426, { token: OPERATOR });

  // ---- The domain, as the kiosk and the dashboard read it.
  for (const token of [KIOSK, OPERATOR]) {
    const d = await expect(c, port, "GET", "/api/v1/domain", "/api/v1/domain", 200, { token });
    check(JSON.stringify(d.json?.catalogue?.map((i) => i.id)) === JSON.stringify(["soda", "beer", "soup", "cereal", "biscuits"]),
      `the supermarket's catalogue (got ${JSON.stringify(d.json?.catalogue)})`);
  }

  // ---- The paper's run: the assistant's report, the kiosk's soda, to delivered.
  await expect(c, port, "GET", "/api/v1/state", "/api/v1/state", 200, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/task", "/api/v1/task", 200, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/world", "/api/v1/world", 200, { token: OPERATOR });
  await expect(c, port, "POST", "/api/v1/reports", "/api/v1/reports", 202, {
    token: OPERATOR,
    body: { placed: [{ item: "soda", location: "shelf1" }, { item: "beer", location: "shelf1" },
      { item: "soup", location: "shelf2" }, { item: "biscuits", location: "shelf3" }] },
  });
  const placed = await expect(c, port, "POST", "/api/v1/orders", "/api/v1/orders", 202,
    { token: KIOSK, body: { item: "soda" } });
  const id = placed.json?.id;
  await expect(c, port, "GET", "/api/v1/orders/{id}", `/api/v1/orders/${id}`, 200, { token: KIOSK });
  // Mid-run snapshots: the situation and the robot as they change.
  await expect(c, port, "GET", "/api/v1/state", "/api/v1/state", 200, { token: OPERATOR });
  const fleet = await expect(c, port, "GET", "/api/v1/robots", "/api/v1/robots", 200, { token: OPERATOR });
  check(fleet.json?.robots?.length === 1 && fleet.json.robots[0].name === "golem",
    `a fleet of one, golem (got ${JSON.stringify(fleet.json?.robots?.map((r) => r.name))})`);
  await expect(c, port, "GET", "/api/v1/state", "/api/v1/state?robot=golem", 200, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/state", "/api/v1/state?robot=nobody", 404, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/task", "/api/v1/task", 200, { token: OPERATOR });
  const delivered = await until("the kiosk's soda delivered", async () => {
    const r = await call(port, "GET", `/api/v1/orders/${id}`, { token: KIOSK });
    return r.json?.status === "delivered" || r.json?.status === "failed" ? r : undefined;
  });
  check(delivered?.json?.status === "delivered", `the soda is delivered (got ${delivered?.json?.status})`);
  await expect(c, port, "GET", "/api/v1/orders/{id}", `/api/v1/orders/${id}`, 200, { token: KIOSK });
  await expect(c, port, "GET", "/api/v1/orders/{id}", `/api/v1/orders/${id}`, 200, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/orders", "/api/v1/orders", 200, { token: KIOSK });
  await expect(c, port, "GET", "/api/v1/orders", "/api/v1/orders?status=delivered&limit=5", 200, { token: OPERATOR });
  const op = await expect(c, port, "POST", "/api/v1/orders", "/api/v1/orders", 202, { token: OPERATOR, body: { item: "beer" } });
  // Another client's order: 404 (the kiosk is not told it exists) or 403.
  await expect(c, port, "GET", "/api/v1/orders/{id}", `/api/v1/orders/${op.json?.id}`, [404, 403], { token: KIOSK });

  const cycles = await until("two cycles listed", async () => {
    const r = await call(port, "GET", "/api/v1/cycles", { token: OPERATOR });
    return r.json?.cycles?.length >= 2 ? r : undefined;
  }, 30);
  await expect(c, port, "GET", "/api/v1/cycles", "/api/v1/cycles", 200, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/cycles", "/api/v1/cycles?limit=1", 200, { token: OPERATOR });
  for (const cy of cycles?.json?.cycles || []) {
    const one = await expect(c, port, "GET", "/api/v1/cycles/{id}", `/api/v1/cycles/${cy.id}`, 200, { token: OPERATOR });
    check(one.json?.trees && typeof one.json.trees === "object", `cycle ${cy.id} has its trees`);
  }
  await expect(c, port, "GET", "/api/v1/help", "/api/v1/help", 200, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/help", "/api/v1/help?status=pending", 200, { token: OPERATOR });
  // The run as a download: JSON as the document's RunExport, and MCAP as bytes.
  const runId = (await call(port, "GET", "/api/v1/state", { token: OPERATOR })).json?.run_id;
  const exported = await expect(c, port, "GET", "/api/v1/runs/{id}/export", `/api/v1/runs/${runId}/export`, 200,
    { token: OPERATOR });
  check(exported.json?.run?.id === runId && exported.json?.cycles?.length >= 2, `run ${runId} exported with its cycles`);
  const mcap = await fetch(`http://127.0.0.1:${port}/api/v1/runs/${runId}/export?format=mcap`,
    { headers: { Authorization: `Bearer ${OPERATOR}` } });
  const bytes = new Uint8Array(await mcap.arrayBuffer());
  check(mcap.status === 200 && mcap.headers.get("content-type") === "application/octet-stream" &&
    mcap.headers.get("content-disposition") === `attachment; filename="situate-run-${runId}.mcap"` &&
    Buffer.from(bytes.subarray(0, 8)).equals(Buffer.from([0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a])),
    `format=mcap: 200 application/octet-stream, named situate-run-${runId}.mcap, MCAP's magic (got ${mcap.status} ${mcap.headers.get("content-type")})`);
  await expect(c, port, "GET", "/api/v1/state", "/api/v1/state", 200, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/world", "/api/v1/world", 200, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/task", "/api/v1/task", 200, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/health", "/api/v1/health", 200);

  // ---- Speech: a question (200), a request (202), an operator's report (202); a kiosk's report
  // (403), words not understood (422), a bad body (400), too long (413), what ran out (409: the
  // world's one soda was delivered).
  const soup = await expect(c, port, "POST", "/api/v1/speech", "/api/v1/speech", 200,
    { token: KIOSK, body: { text: "where is the soup?" } });
  check(soup.json?.kind === "question" && /soup/.test(soup.json?.answer || ""), `a question is answered (${soup.text})`);
  await expect(c, port, "POST", "/api/v1/speech", "/api/v1/speech", 403,
    { token: KIOSK, body: { text: "the cereal is on shelf two" } });
  await expect(c, port, "POST", "/api/v1/speech", "/api/v1/speech", 422, { token: KIOSK, body: { text: "blorp zzxq" } });
  await expect(c, port, "POST", "/api/v1/speech", "/api/v1/speech", 400, { token: KIOSK, body: { text: 5 } });
  await expect(c, port, "POST", "/api/v1/speech", "/api/v1/speech", 413,
    { token: KIOSK, raw: `{"text":"${"a ".repeat(50000)}"}` });
  const soldOut = await expect(c, port, "POST", "/api/v1/speech", "/api/v1/speech", 409,
    { token: KIOSK, body: { text: "could I have a soda please" } });
  check(soldOut.json?.error?.code === "out_of_stock", `the soda asked for again is out of stock (${soldOut.text})`);
  await expect(c, port, "POST", "/api/v1/speech", "/api/v1/speech", 202,
    { token: OPERATOR, body: { text: "the cereal is on shelf two" } });
  const asked = await expect(c, port, "POST", "/api/v1/speech", "/api/v1/speech", 202,
    { token: KIOSK, body: { text: "could I have the biscuits please" } });
  const biscuits = asked.json?.orders?.[0]?.id;
  check(asked.json?.kind === "request" && asked.json?.orders?.length === 1, `one order for the biscuits (${asked.text})`);

  // ---- Help answered: the simulator frozen (SIGSTOP) while it serves the biscuits, the robot
  // lost and asking check(robot); thawed, the help is answered with resume (200).
  await until("the biscuits in progress", async () => {
    const r = await call(port, "GET", `/api/v1/orders/${biscuits}`, { token: KIOSK });
    return r.json?.status === "in_progress" ? r : undefined;
  });
  const simPid = (await call(port, "GET", "/api/v1/health")).json?.robot_detail?.sim_pid;
  check(simPid > 0, `the simulator's pid (${simPid})`);
  let help;
  if (simPid > 0) {
    process.kill(simPid, "SIGSTOP");
    try {
      help = await until("a help request", async () => {
        const r = await call(port, "GET", "/api/v1/help?status=pending", { token: OPERATOR });
        return r.json?.help?.[0];
      });
      await expect(c, port, "GET", "/api/v1/help", "/api/v1/help?status=pending", 200, { token: OPERATOR });
    } finally {
      process.kill(simPid, "SIGCONT");
    }
  }
  check(help?.question === "check(robot)", `the frozen robot asks check(robot) (${JSON.stringify(help)})`);
  await until("the thawed robot", async () => {
    const r = await call(port, "GET", "/api/v1/health");
    return r.json?.robot_detail?.link === "alive" ? r : undefined;
  });
  if (help) {
    await expect(c, port, "POST", "/api/v1/help/{id}/answer", `/api/v1/help/${help.id}/answer`, 200,
      { token: OPERATOR, body: { answer: "resume" } });
    await expect(c, port, "POST", "/api/v1/help/{id}/answer", `/api/v1/help/${help.id}/answer`, 409,
      { token: OPERATOR, body: { answer: "resume" } });
  }
  const served = await until("the biscuits asked for served", async () => {
    const r = await call(port, "GET", `/api/v1/orders/${biscuits}`, { token: KIOSK });
    return r.json?.status === "delivered" || r.json?.status === "failed" ? r : undefined;
  });
  check(served?.json?.status === "delivered", `the biscuits are delivered (got ${served?.json?.status})`);

  // ---- Cancels. A cycle: none runs now, so nothing is cancelled (202, running false).
  const cancelled = await expect(c, port, "POST", "/api/v1/cycles/cancel", "/api/v1/cycles/cancel", 202, { token: OPERATOR });
  check(cancelled.json?.running === false, `no cycle runs while the robot is idle (${cancelled.text})`);
  // An order: under the emergency stop the robot takes nothing up, so an order waits and can be
  // cancelled (200, failed with the reason); then it is not waiting (409); an unknown one, 404.
  await expect(c, port, "POST", "/api/v1/emergency-stop", "/api/v1/emergency-stop", 200, { token: OPERATOR });
  await expect(c, port, "GET", "/api/v1/state", "/api/v1/state", 200, { token: OPERATOR });
  const waiting = await expect(c, port, "POST", "/api/v1/orders", "/api/v1/orders", 202, { token: OPERATOR, body: { item: "soup" } });
  const wid = waiting.json?.id;
  const gone = await expect(c, port, "POST", "/api/v1/orders/{id}/cancel", `/api/v1/orders/${wid}/cancel`, 200, { token: OPERATOR });
  check(gone.json?.status === "failed" && /cancelled/.test(gone.json?.reason || ""), `the waiting order is cancelled (${gone.text})`);
  await expect(c, port, "POST", "/api/v1/orders/{id}/cancel", `/api/v1/orders/${wid}/cancel`, 409, { token: OPERATOR });
  await expect(c, port, "POST", "/api/v1/orders/{id}/cancel", "/api/v1/orders/999999/cancel", 404, { token: OPERATOR });
  await expect(c, port, "POST", "/api/v1/emergency-stop", "/api/v1/emergency-stop", 200,
    { token: OPERATOR, body: { engaged: false } });
  await expect(c, port, "POST", "/api/v1/reset", "/api/v1/reset", 202, { token: OPERATOR, body: { world: "paper" } });
  await expect(c, port, "GET", "/api/v1/health", "/api/v1/health", 200);

  // ---- 3. Every operation was called, a success of it validated.
  const notJson = new Set(["GET /api/v1/stream", "GET /metrics"]);
  for (const [p, item] of Object.entries(doc.paths)) {
    for (const m of Object.keys(item)) {
      const key = `${m.toUpperCase()} ${p}`;
      if (notJson.has(key)) continue;
      const got = [...(validated.get(key) || [])];
      check(got.some((st) => st >= 200 && st < 300),
        `${key}: a success response was validated (got ${got.length ? got.join(", ") : "no call"})`);
    }
  }
}

async function main() {
  if (process.argv.length !== 4) {
    console.error("usage: node contract.test.mjs BIN_DIR SOURCE_DIR");
    process.exit(2);
  }
  const [binDir, sourceDir] = process.argv.slice(2).map((p) => path.resolve(p));
  const tmp = mkdtempSync(path.join(tmpdir(), "situate-contract-"));
  let s;
  try {
    s = await startContractServer(binDir, sourceDir, tmp);
    await run(s);
  } catch (e) {
    check(false, `the run: ${e.stack || e}`);
  } finally {
    if (s) {
      await stopServer(s);
      if (failed()) console.log("server stderr:\n" + s.stderr());
    }
    rmSync(tmp, { recursive: true, force: true });
  }
  finish();
}

main();
