#!/usr/bin/env node
// A logged run as MCAP (issue 16, item 4), read back with @mcap/core, the library Foxglove reads
// MCAP with.
//
// usage: node mcap.test.mjs BIN_DIR SOURCE_DIR
//
// 1. A run with every kind of record: situate-server --robot sim on a world without soda and
//    the supermarket's task without its lost(Item) arcs, so the kiosk's soda takes inference
//    cycles, then a help request (answered give_up), then fails.
// 2. The run exported by the command line (--export-run ID as JSON; --format mcap to stdout and
//    to --out FILE) and by GET /api/v1/runs/{id}/export of a second server on the same
//    database: the same bytes everywhere; 404 for an unknown run, 400 for an unknown format,
//    401/403; the command line refuses mcap to a terminal and bad flags.
// 3. Every record of the file: the magic at both ends; each top-level record's opcode and
//    length; the Header; each Schema (jsonschema, valid JSON Schema in the subset Foxglove
//    reads) and Channel (json); every Message against the run's JSON export (the same record
//    less its null fields, in time order, log_time and publish_time the record's time in ns,
//    sequence counting per channel) and against its channel's schema (ajv); the chunks' CRCs and Message Indexes; the Metadata; Data End's
//    CRC; the summary (schemas, channels, Statistics counts and times, Metadata and Chunk
//    Indexes, Summary Offsets) through McapIndexedReader, which checks the summary CRC; the
//    Footer. A flipped byte in a chunk is refused (the CRCs are really checked).
//
// Needs node (18 or later) and this folder's node_modules (npm ci). Runs situate-sim as the
// server's child over DDS: set CYCLONEDDS_URI to the loopback file (ctest does).
import { spawnSync } from "node:child_process";
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { isDeepStrictEqual } from "node:util";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import Ajv from "ajv";
import { check, failed, finish, until } from "./checks.mjs";
import { startServer, stopServer } from "./server_process.mjs";

const OPERATOR = "mcap-operator-token";
const KIOSK = "mcap-kiosk-token";
const MAGIC = Buffer.from([0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a]);
const OP = { Header: 1, Footer: 2, Schema: 3, Channel: 4, Message: 5, Chunk: 6, MessageIndex: 7, ChunkIndex: 8,
  Statistics: 0x0b, Metadata: 0x0c, MetadataIndex: 0x0d, SummaryOffset: 0x0e, DataEnd: 0x0f };
const NAME = Object.fromEntries(Object.entries(OP).map(([k, v]) => [v, k]));


// A record for a message: bigints as text, maps as their entries.
const show = (x) => JSON.stringify(x, (_, v) => (typeof v === "bigint" ? String(v) : v instanceof Map ? [...v] : v));

// CRC-32 (IEEE, as zlib; Node 18 has no zlib.crc32).
const CRC_TABLE = Array.from({ length: 256 }, (_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});
function crc32(bytes) {
  let c = 0xffffffff;
  for (const b of bytes) c = CRC_TABLE[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

// ---- The run ------------------------------------------------------------------------------

function fixtures(sourceDir, tmp) {
  mkdirSync(path.join(tmp, "worlds"));
  writeFileSync(path.join(tmp, "worlds/nosoda.json"), JSON.stringify({
    description: "No soda anywhere: the robot runs out of hypotheses and asks for help.",
    robot: { at: "customer" },
    contents: { shelf1: ["beer"], shelf2: ["soup"], shelf3: ["biscuits"], warehouse: [] },
    report: [{ item: "soda", at: "shelf1" }, { item: "beer", at: "shelf1" }, { item: "soup", at: "shelf2" },
      { item: "biscuits", at: "shelf3" }],
    outcomes: "certain",
    seed: 7,
  }));
  // Without the arcs for lost(Item), a soda found nowhere calls for help (web/tests does the same).
  const task = JSON.parse(readFileSync(path.join(sourceDir, "inference/domains/supermarket/task.json"), "utf8"));
  for (const t of task.tasks)
    for (const s of t.situations) if (s.arcs) s.arcs = s.arcs.filter((a) => a.expect !== "lost(Item)");
  writeFileSync(path.join(tmp, "task-help.json"), JSON.stringify(task));
  const config = {
    listen: { address: "127.0.0.1", port: 0 },
    io_threads: 2,
    tokens: [
      { token: OPERATOR, role: "operator", name: "operator" },
      { token: KIOSK, role: "kiosk", name: "kiosk-1" },
    ],
    robot: "sim",
    world: path.join(tmp, "worlds/nosoda.json"),
    domain: path.join(sourceDir, "inference/domains/supermarket/domain.json"),
    task: path.join(tmp, "task-help.json"),
    step_delay_ms: 0,
  };
  const file = path.join(tmp, "mcap.json");
  writeFileSync(file, JSON.stringify(config));
  return file;
}

async function call(port, method, url, { token, body } = {}) {
  const headers = {};
  if (token) headers.Authorization = `Bearer ${token}`;
  if (body !== undefined) headers["Content-Type"] = "application/json";
  const r = await fetch(`http://127.0.0.1:${port}${url}`,
    { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  const bytes = Buffer.from(await r.arrayBuffer());
  let json;
  try {
    json = JSON.parse(bytes.toString("utf8"));
  } catch {
    json = undefined;
  }
  return { status: r.status, headers: r.headers, bytes, json };
}

// The paper's report, the kiosk's soda, the help request answered give_up: the run's id.
async function drive(port) {
  const report = await call(port, "POST", "/api/v1/reports", { token: OPERATOR, body: { placed: [
    { item: "soda", location: "shelf1" }, { item: "beer", location: "shelf1" },
    { item: "soup", location: "shelf2" }, { item: "biscuits", location: "shelf3" }] } });
  check(report.status === 202, `the assistant's report: 202 (got ${report.status})`);
  const order = await call(port, "POST", "/api/v1/orders", { token: KIOSK, body: { item: "soda" } });
  check(order.status === 202, `the kiosk's soda: 202 (got ${order.status})`);
  const help = await until("a help request", async () =>
    (await call(port, "GET", "/api/v1/help?status=pending", { token: OPERATOR })).json?.help?.[0]);
  if (help) {
    const a = await call(port, "POST", `/api/v1/help/${help.id}/answer`, { token: OPERATOR, body: { answer: "give_up" } });
    check(a.status === 200, `help answered give_up (got ${a.status})`);
  }
  const ended = await until("the soda's order to end", async () => {
    const o = (await call(port, "GET", `/api/v1/orders/${order.json?.id}`, { token: KIOSK })).json;
    return o?.status === "failed" || o?.status === "delivered" ? o : undefined;
  });
  check(ended?.status === "failed", `no soda anywhere: the order fails (got ${ended?.status})`);
  return (await call(port, "GET", "/api/v1/state", { token: OPERATOR })).json?.run_id;
}

// ---- The exports --------------------------------------------------------------------------

function cli(binDir, tmp, args) {
  const r = spawnSync(path.join(binDir, "situate-server"), args, { cwd: tmp, maxBuffer: 1 << 28 });
  return { status: r.status, stdout: r.stdout, stderr: r.stderr.toString() };
}

async function exports(binDir, tmp, configFile, db, runId) {
  const base = ["--db", db, "--export-run", String(runId)];
  const json = cli(binDir, tmp, base);
  check(json.status === 0, `--export-run ${runId}: exit 0 (got ${json.status}: ${json.stderr})`);
  const exported = JSON.parse(json.stdout.toString("utf8"));
  const piped = cli(binDir, tmp, [...base, "--format", "mcap"]);
  check(piped.status === 0, `--format mcap to a pipe: exit 0 (got ${piped.status}: ${piped.stderr})`);
  const out = path.join(tmp, "run.mcap");
  const file = cli(binDir, tmp, [...base, "--format", "mcap", "--out", out]);
  check(file.status === 0, `--format mcap --out FILE: exit 0 (got ${file.status}: ${file.stderr})`);
  const written = readFileSync(out);
  check(written.equals(piped.stdout), "--out FILE holds the same bytes as stdout");
  const again = cli(binDir, tmp, [...base, "--format", "json", "--out", path.join(tmp, "run.json")]);
  check(again.status === 0 && isDeepStrictEqual(JSON.parse(readFileSync(path.join(tmp, "run.json"), "utf8")), exported),
    "--format json --out FILE: the same JSON as stdout");

  // Refusals.
  const terminal = spawnSync("script", ["-qec", [path.join(binDir, "situate-server"), ...base, "--format", "mcap"]
    .map((a) => `'${a}'`).join(" "), "/dev/null"], { cwd: tmp });
  if (terminal.error) console.log(`(no script(1): mcap to a terminal not tried: ${terminal.error.message})`);
  else {
    const said = terminal.stdout.toString();
    check(terminal.status === 2 && /binary/.test(said) && !said.includes("MCAP0"),
      `--format mcap to a terminal: refused with exit 2 and why (got ${terminal.status}: ${said.slice(0, 200)})`);
  }
  for (const [args, code, what] of [
    [[...base, "--format", "xml"], 2, "--format xml"],
    [["--db", db, "--format", "mcap"], 2, "--format without --export-run"],
    [["--db", db, "--export-run", "999999", "--format", "mcap"], 1, "--export-run of an unknown run"],
  ]) {
    const r = cli(binDir, tmp, args);
    check(r.status === code && r.stdout.length === 0 && r.stderr.length > 0,
      `${what}: exit ${code}, nothing on stdout, why on stderr (got ${r.status}: ${r.stderr.trim()})`);
  }

  // The API of a second server on the same database: the same bytes.
  const s = await startServer(binDir, ["--config", configFile, "--port", "0", "--db", db], tmp);
  try {
    const url = `/api/v1/runs/${runId}/export`;
    const mcap = await call(s.port, "GET", `${url}?format=mcap`, { token: OPERATOR });
    check(mcap.status === 200 && mcap.headers.get("content-type") === "application/octet-stream",
      `GET ${url}?format=mcap: 200 application/octet-stream (got ${mcap.status} ${mcap.headers.get("content-type")})`);
    check(mcap.headers.get("content-disposition") === `attachment; filename="situate-run-${runId}.mcap"`,
      `GET ${url}?format=mcap names the file (got ${mcap.headers.get("content-disposition")})`);
    check(mcap.bytes.equals(piped.stdout),
      `GET ${url}?format=mcap serves the command line's bytes (${mcap.bytes.length} against ${piped.stdout.length})`);
    const j = await call(s.port, "GET", url, { token: OPERATOR });
    check(j.status === 200 && j.headers.get("content-type") === "application/json" && isDeepStrictEqual(j.json, exported),
      `GET ${url}: the command line's JSON (got ${j.status})`);
    check(j.bytes.equals(json.stdout), `GET ${url}: byte for byte the command line's JSON`);
    const missing = await call(s.port, "GET", "/api/v1/runs/999999/export?format=mcap", { token: OPERATOR });
    check(missing.status === 404 && missing.json?.error?.code === "not_found" && /no run 999999/.test(missing.json?.error?.message),
      `an unknown run: 404 not_found, as JSON (got ${missing.status} ${missing.bytes.toString().slice(0, 120)})`);
    const bad = await call(s.port, "GET", `${url}?format=xml`, { token: OPERATOR });
    check(bad.status === 400 && bad.json?.error?.code === "bad_request", `format=xml: 400 (got ${bad.status})`);
    const anon = await call(s.port, "GET", `${url}?format=mcap`);
    check(anon.status === 401, `no token: 401 (got ${anon.status})`);
    const kiosk = await call(s.port, "GET", `${url}?format=mcap`, { token: KIOSK });
    check(kiosk.status === 403, `a kiosk's token: 403 (got ${kiosk.status})`);
  } finally {
    await stopServer(s);
  }
  return { exported, bytes: piped.stdout };
}

// ---- The file -----------------------------------------------------------------------------

// Why Foxglove could not read `schema` as a message's datatypes, or []: the subset of JSON Schema
// its reader (@foxglove/mcap-support, parseJsonSchema) takes. An object lists its properties;
// each has one type of boolean, string, number, integer, object or array; an array's items have
// one of them too (not array); no null, no union of types.
function foxgloveFaults(schema, where) {
  if (schema?.type !== "object") return [`${where}: not "type": "object"`];
  if (!schema.properties || typeof schema.properties !== "object") return [`${where}: an object without properties`];
  const faults = [];
  const scalar = ["boolean", "string", "number", "integer"];
  for (const [name, p] of Object.entries(schema.properties)) {
    const at = `${where}.${name}`;
    if (p.oneOf || p.anyOf) faults.push(`${at}: a union`);
    else if (p.type === "object") faults.push(...foxgloveFaults(p, at));
    else if (p.type === "array") {
      if (p.items?.type === "object") faults.push(...foxgloveFaults(p.items, `${at}[]`));
      else if (!scalar.includes(p.items?.type)) faults.push(`${at}: items of type ${JSON.stringify(p.items?.type)}`);
    } else if (!scalar.includes(p.type)) faults.push(`${at}: type ${JSON.stringify(p.type)}`);
    else if (p.contentEncoding !== undefined && p.contentEncoding !== "base64") faults.push(`${at}: contentEncoding`);
  }
  return faults;
}

// The top-level records between the magics: [{op, offset, length (whole record)}].
function walk(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const out = [];
  let at = MAGIC.length;
  while (at < bytes.length - MAGIC.length) {
    const op = bytes[at];
    const len = Number(view.getBigUint64(at + 1, true));
    out.push({ op, offset: at, length: 9 + len });
    at += 9 + len;
  }
  check(at === bytes.length - MAGIC.length, `the records end where the trailing magic begins (${at})`);
  return out;
}

// What the file must hold: the export's records on their channels, in time order, each less
// its null fields.
function expected(exported) {
  const all = [];
  const add = (list, topic, key) => {
    for (const r of exported[list])
      all.push({ topic: topic(r), time: BigInt(r[key]) * 1000000n,
        record: Object.fromEntries(Object.entries(r).filter(([, v]) => v !== null)) });
  };
  add("cycles", () => "/situate/cycles", "started_ms");
  add("events", (r) => `/situate/events/${r.type}`, "time_ms");
  add("orders", () => "/situate/orders", "created_ms");
  add("help_requests", () => "/situate/help_requests", "created_ms");
  // A stable sort: the log's order among equal times.
  return all.map((x, i) => [x, i]).sort((a, b) => (a[0].time < b[0].time ? -1 : a[0].time > b[0].time ? 1 : a[1] - b[1]))
    .map(([x]) => x);
}

async function checkFile(bytes, exported, runId) {
  check(bytes.subarray(0, 8).equals(MAGIC) && bytes.subarray(bytes.length - 8).equals(MAGIC), "the magic at both ends");
  const top = walk(bytes);
  const want = expected(exported);
  const kinds = ["cycles", "events", "orders", "help_requests"];
  for (const k of kinds) check(exported[k].length > 0, `the run has ${k} (${exported[k].length})`);
  const types = new Set(exported.events.map((e) => e.type));
  for (const t of ["situation", "emotion", "cycle", "order", "help", "robot"]) check(types.has(t), `the run logged ${t} events`);

  // Every record in order, through the stream reader (chunks included, CRCs checked).
  const reader = new McapStreamReader({ includeChunks: true, validateCrcs: true });
  reader.append(bytes);
  const records = [];
  for (let r; (r = reader.nextRecord()); ) records.push(r);
  check(reader.done(), "the stream reader reached the footer and the trailing magic");
  const dataEnd = records.findIndex((r) => r.type === "DataEnd");
  // Schema, Channel and Message records of the data section are all inside chunks.
  const topLevel = records.filter((r, i) => i > dataEnd || !["Schema", "Channel", "Message"].includes(r.type));
  check(topLevel.length === top.length && topLevel.every((r, i) => OP[r.type] === top[i].op),
    `each top-level record's opcode and length (${top.map((t) => NAME[t.op]).join(" ")})`);
  const at = (type) => top.filter((t) => t.op === OP[type]);

  // Header.
  const header = records[0];
  check(header.type === "Header" && header.profile === "" && /^situate-server \d/.test(header.library),
    `the Header: profile "", library situate-server VERSION (got ${JSON.stringify(header)})`);

  // Metadata: the run itself.
  const meta = records.filter((r) => r.type === "Metadata");
  check(meta.length === 1 && meta[0].name === "situate-run", "one Metadata record, situate-run");
  const m = meta[0]?.metadata ?? new Map();
  check(m.get("id") === String(runId) && m.get("started_ms") === String(exported.run.started_ms) &&
    m.get("domain") === exported.run.domain && m.get("world") === exported.run.world &&
    isDeepStrictEqual(JSON.parse(m.get("config") ?? "null"), exported.run.config) && m.get("format") === "situate-run" &&
    m.get("schema_version") === String(exported.schema_version), `the Metadata is the run (got ${JSON.stringify([...m])})`);

  // Schemas and channels, as the data section introduces them.
  const data = records.slice(0, dataEnd);
  const schemas = new Map(data.filter((r) => r.type === "Schema").map((s) => [s.id, s]));
  const channels = new Map(data.filter((r) => r.type === "Channel").map((c) => [c.id, c]));
  const topics = [...new Set(want.map((w) => w.topic))].sort();
  check(isDeepStrictEqual([...channels.values()].map((c) => c.topic).sort(), topics),
    `a channel per kind of record the run holds (got ${[...channels.values()].map((c) => c.topic)}; want ${topics})`);
  const ajv = new Ajv({ allErrors: true, strict: true, allowUnionTypes: true });
  const validators = new Map();
  for (const s of schemas.values()) {
    let doc;
    try {
      doc = JSON.parse(new TextDecoder().decode(s.data));
    } catch {
      doc = undefined;
    }
    check(s.id > 0 && s.encoding === "jsonschema" && doc?.type === "object" && s.name === doc.title,
      `schema ${s.id} ${s.name}: jsonschema, an object schema titled as named`);
    const faults = foxgloveFaults(doc, s.name);
    check(faults.length === 0, `schema ${s.name} is in the JSON Schema Foxglove reads: ${faults.join("; ")}`);
    try {
      validators.set(s.id, ajv.compile(doc));
    } catch (e) {
      check(false, `schema ${s.name} compiles: ${e.message}`);
    }
  }
  for (const c of channels.values()) {
    check(c.messageEncoding === "json" && schemas.has(c.schemaId) && c.metadata.size === 0,
      `channel ${c.id} ${c.topic}: json, with its schema (${c.schemaId})`);
  }
  check(schemas.size === channels.size, "a schema per channel");

  // Every message against the store's record, and against its channel's schema.
  const messages = data.filter((r) => r.type === "Message");
  check(messages.length === want.length, `a message per record (${messages.length} of ${want.length})`);
  const sequence = new Map();
  let bad = 0;
  for (let i = 0; i < Math.min(messages.length, want.length); i++) {
    const msg = messages[i];
    const w = want[i];
    const channel = channels.get(msg.channelId);
    const seq = (sequence.get(msg.channelId) ?? 0) + 1;
    sequence.set(msg.channelId, seq);
    const json = JSON.parse(new TextDecoder().decode(msg.data));
    const v = validators.get(channel?.schemaId);
    const ok = channel?.topic === w.topic && msg.logTime === w.time && msg.publishTime === w.time &&
      msg.sequence === seq && isDeepStrictEqual(json, w.record) && v?.(json);
    if (!ok && bad++ < 5)
      check(false, `message ${i} on ${channel?.topic} (want ${w.topic} at ${w.time}, sequence ${seq}): ` +
        `${JSON.stringify(json).slice(0, 160)} ${JSON.stringify(v?.errors ?? null)}`);
  }
  check(bad === 0, `every message is the store's record, at its time, valid against its schema (${bad} not)`);
  for (let i = 1; i < messages.length; i++)
    if (messages[i].logTime < messages[i - 1].logTime) {
      check(false, `messages in time order (${i})`);
      break;
    }

  // Chunks and their message indexes: each index lists its channel's messages of the chunk.
  const chunks = records.filter((r) => r.type === "Chunk");
  check(chunks.length >= 1 && chunks.length === at("Chunk").length, `chunks (${chunks.length})`);
  for (const c of chunks)
    check(c.compression === "" && c.uncompressedCrc === crc32(c.records) && BigInt(c.records.length) === c.uncompressedSize,
      "a chunk: uncompressed, its CRC and size right");
  const indexes = records.filter((r) => r.type === "MessageIndex");
  const indexed = indexes.reduce((n, x) => n + x.records.length, 0);
  check(indexed === messages.length, `the message indexes list every message once (${indexed})`);

  // Data End: the CRC of everything before it.
  const de = at("DataEnd")[0];
  check(records[dataEnd].dataSectionCrc === crc32(bytes.subarray(0, de.offset)) && records[dataEnd].dataSectionCrc !== 0,
    "Data End holds the data section's CRC-32");

  // The summary, as an indexed reader (Foxglove's way in) sees it.
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const ix = await McapIndexedReader.Initialize({ readable });
  const footer = records[records.length - 1];
  check(footer.type === "Footer" && footer.summaryStart === BigInt(de.offset + de.length) &&
    footer.summaryOffsetStart === BigInt(at("SummaryOffset")[0]?.offset ?? -1) && footer.summaryCrc !== 0,
    `the Footer points at the summary and its offsets, with a CRC (${show(footer)})`);
  check(isDeepStrictEqual(ix.footer, footer) && isDeepStrictEqual(ix.header, header), "the indexed reader reads the same Header and Footer");
  check(ix.dataSectionCrc === records[dataEnd].dataSectionCrc, "the indexed reader finds Data End");
  check([...schemas.values()].every((s) => isDeepStrictEqual(ix.schemasById.get(s.id), s)) && ix.schemasById.size === schemas.size,
    "the summary repeats every schema");
  check([...channels.values()].every((c) => isDeepStrictEqual(ix.channelsById.get(c.id), c)) && ix.channelsById.size === channels.size,
    "the summary repeats every channel");
  const st = ix.statistics;
  const counts = new Map();
  for (const msg of messages) counts.set(msg.channelId, (counts.get(msg.channelId) ?? 0n) + 1n);
  check(st && st.messageCount === BigInt(want.length) && st.schemaCount === schemas.size && st.channelCount === channels.size &&
    st.attachmentCount === 0 && st.metadataCount === 1 && st.chunkCount === chunks.length &&
    st.messageStartTime === want[0]?.time && st.messageEndTime === want[want.length - 1]?.time &&
    isDeepStrictEqual(st.channelMessageCounts, counts),
    `the Statistics count what the file holds (${show(st)})`);
  check(ix.metadataIndexes.length === 1 && ix.metadataIndexes[0].name === "situate-run" &&
    ix.metadataIndexes[0].offset === BigInt(at("Metadata")[0].offset) && ix.metadataIndexes[0].length === BigInt(at("Metadata")[0].length),
    "the Metadata Index points at the Metadata");
  const chunkAt = at("Chunk");
  check(ix.chunkIndexes.length === chunks.length && ix.chunkIndexes.every((k, i) =>
    k.chunkStartOffset === BigInt(chunkAt[i].offset) && k.chunkLength === BigInt(chunkAt[i].length) &&
    k.messageStartTime === chunks[i].messageStartTime && k.messageEndTime === chunks[i].messageEndTime &&
    k.compression === "" && k.uncompressedSize === chunks[i].uncompressedSize &&
    [...k.messageIndexOffsets.values()].every((o) => bytes[Number(o)] === OP.MessageIndex)),
  "a Chunk Index per chunk, pointing at it and at its message indexes");
  const groups = [...ix.summaryOffsetsByOpcode.values()];
  check(isDeepStrictEqual(groups.map((g) => g.groupOpcode).sort((a, b) => a - b), [OP.Schema, OP.Channel, OP.ChunkIndex, OP.Statistics, OP.MetadataIndex]),
    "a Summary Offset per group of the summary");
  for (const g of groups) {
    const inGroup = top.filter((t) => t.op === g.groupOpcode && t.offset >= Number(footer.summaryStart));
    check(inGroup.length > 0 && BigInt(inGroup[0].offset) === g.groupStart &&
      g.groupLength === BigInt(inGroup.reduce((n, t) => n + t.length, 0)),
    `Summary Offset of ${NAME[g.groupOpcode]} spans its group`);
  }
  // The messages by the index (time order, across chunks) are the stream's.
  const viaIndex = [];
  for await (const msg of ix.readMessages()) viaIndex.push(msg);
  check(isDeepStrictEqual(viaIndex, messages), `the indexed reader reads the same ${messages.length} messages`);

  console.log(`run ${runId}: ${bytes.length} bytes, ${messages.length} messages on ${channels.size} channels ` +
    `(${[...channels.values()].map((c) => `${c.topic} ${counts.get(c.id)}`).join(", ")}), ${chunks.length} chunks`);

  // A flipped byte in the first chunk's records is caught.
  const broken = Buffer.from(bytes);
  broken[chunkAt[0].offset + 9 + 40 + Math.floor(chunks[0].records.length / 2)] ^= 0xff;
  let refused = "";
  try {
    const r = new McapStreamReader({ validateCrcs: true });
    r.append(broken);
    while (r.nextRecord()) {}
  } catch (e) {
    refused = e.message;
  }
  check(/CRC/i.test(refused), `a flipped byte in a chunk fails its CRC (${refused || "not refused"})`);
}

async function main() {
  if (process.argv.length !== 4) {
    console.error("usage: node mcap.test.mjs BIN_DIR SOURCE_DIR");
    process.exit(2);
  }
  const [binDir, sourceDir] = process.argv.slice(2).map((p) => path.resolve(p));
  const tmp = mkdtempSync(path.join(tmpdir(), "situate-mcap-"));
  let s;
  try {
    const configFile = fixtures(sourceDir, tmp);
    const db = path.join(tmp, "mcap.db");
    s = await startServer(binDir, ["--config", configFile, "--port", "0", "--db", db], tmp);
    const runId = await drive(s.port);
    check(Number.isInteger(runId), `the state names the run (${runId})`);
    const code = await stopServer(s); // its log written, the run is whole
    check(code === 0, `the server stops cleanly (${code})`);
    const { exported, bytes } = await exports(binDir, tmp, configFile, db, runId);
    await checkFile(bytes, exported, runId);
  } catch (e) {
    check(false, `the run: ${e.stack || e}`);
  } finally {
    if (s && failed()) console.log(`server stderr:\n${s.stderr()}`);
    rmSync(tmp, { recursive: true, force: true });
  }
  finish();
}

main();
