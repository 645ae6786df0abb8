// The dashboard and the kiosk in a real browser (Debian's Chromium, headless, driven by
// playwright-core) against the real situate-server on 127.0.0.1.
//
// usage: node --test web/tests/browser.test.mjs BIN_DIR SOURCE_DIR [SCREENSHOT_DIR]
//
// It signs in on the dashboard and reloads; orders the paper's soda from a kiosk whose buttons
// are the domain's catalogue (GET /api/v1/domain) and waits for "delivered"; checks that the
// face went through surprise to happiness (every emotion the page showed is recorded, not
// sampled on a timer); finds the paper's diagnosis on the chosen path in the cycle viewer;
// resets to a world without soda, orders again and answers the robot's help request with
// give_up; restarts the server and sees the stream come back. Then a second server runs a
// store made by situate-generate, with items and places the paper does not have: its kiosk
// shows exactly that domain's catalogue and orders one of them, its dashboard lays out its
// places, and with an empty catalogue the kiosk says nothing can be ordered.
// Screenshots of each page go to SCREENSHOT_DIR (default BIN_DIR/../web-screenshots).
import assert from "node:assert/strict";
import { execFileSync, spawn } from "node:child_process";
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { createInterface } from "node:readline";
import { after, before, test } from "node:test";
import { chromium } from "playwright-core";

const [bin_dir, source_dir, shots_arg] = process.argv.slice(2).filter((a) => !a.startsWith("--"));
if (!bin_dir || !source_dir) throw new Error("usage: browser.test.mjs BIN_DIR SOURCE_DIR [SCREENSHOT_DIR]");
const SERVER = resolve(bin_dir, "situate-server");
const GENERATE = resolve(bin_dir, "situate-generate");
const SOURCE = resolve(source_dir);
const SHOTS = resolve(shots_arg ?? join(bin_dir, "..", "web-screenshots"));
const OPERATOR = "browser-test-operator-token";
const KIOSK = "browser-test-kiosk-token";
const PAPER_ITEMS = ["soda", "beer", "soup", "cereal", "biscuits"];
const PAPER_DIAGNOSIS = [
  "move(shelf3)",
  "place(biscuits)",
  "move(shelf2)",
  "misplace(soda)",
  "move(shelf1)",
  "place(beer)",
  "misplace(soup)",
];
const WAIT = { timeout: 60000 };

const tmp = mkdtempSync(join(tmpdir(), "situate-web-"));
let server = null;
let port = 0;
let context = null;
let store = null; // the second server, on a generated store: { proc, port }

// ---- The server ---------------------------------------------------------------------------

function write_fixtures() {
  mkdirSync(join(tmp, "worlds"));
  copyFileSync(join(SOURCE, "robot/sim/worlds/paper.json"), join(tmp, "worlds/paper.json"));
  // The assistant says soda is on shelf1, but there is no soda anywhere: after its cycles the
  // robot has no hypothesis left and asks where the soda is.
  writeFileSync(
    join(tmp, "worlds/nosoda.json"),
    JSON.stringify({
      description: "No soda anywhere: the robot runs out of hypotheses and asks for help.",
      robot: { at: "customer" },
      contents: { shelf1: ["beer"], shelf2: ["soup"], shelf3: ["biscuits"], warehouse: [] },
      report: [
        { item: "soda", at: "shelf1" },
        { item: "beer", at: "shelf1" },
        { item: "soup", at: "shelf2" },
        { item: "biscuits", at: "shelf3" },
      ],
      outcomes: "certain",
      seed: 7,
    }),
  );
  // The supermarket's task without its arcs for lost(Item): a soda found nowhere then calls for
  // help (the shipped task ends the order instead), so the help dialog can be tried.
  const task = JSON.parse(readFileSync(join(SOURCE, "inference/domains/supermarket/task.json"), "utf8"));
  for (const t of task.tasks)
    for (const s of t.situations) if (s.arcs) s.arcs = s.arcs.filter((a) => a.expect !== "lost(Item)");
  writeFileSync(join(tmp, "task-help.json"), JSON.stringify(task));
  writeFileSync(
    join(tmp, "config.json"),
    JSON.stringify({
      web_root: join(SOURCE, "web/dist"),
      world: join(tmp, "worlds/paper.json"),
      task: join(tmp, "task-help.json"),
      // A short pause between steps, so the pages show the run as it happens.
      step_delay_ms: 40,
    }),
  );
}

// situate-server with `config` (a file) and `db`, on `at_port` (0: a free one): { proc, port }.
function spawn_server(config, db, at_port = 0) {
  return new Promise((resolve_server, reject) => {
    const env = {
      ...process.env,
      SITUATE_OPERATOR_TOKEN: OPERATOR,
      SITUATE_KIOSK_TOKEN: KIOSK,
      CYCLONEDDS_URI: process.env.CYCLONEDDS_URI ?? `file://${join(SOURCE, "deploy/cyclonedds-loopback.xml")}`,
    };
    const args = ["--config", config, "--port", String(at_port), "--db", db];
    const proc = spawn(SERVER, args, { cwd: tmp, env, stdio: ["ignore", "pipe", "pipe"] });
    let stderr = "";
    proc.stderr.on("data", (d) => (stderr += d));
    const lines = createInterface({ input: proc.stdout });
    lines.once("line", (line) => {
      const m = /^listening on http:\/\/127\.0\.0\.1:(\d+)$/.exec(line.trim());
      if (!m) return reject(new Error(`unexpected first line ${JSON.stringify(line)}; stderr: ${stderr}`));
      resolve_server({ proc, port: Number(m[1]) });
    });
    proc.once("exit", (code) =>
      reject(new Error(`situate-server exited with ${code} before listening; stderr: ${stderr}`)),
    );
  });
}

async function start_server(at_port = 0) {
  const s = await spawn_server(join(tmp, "config.json"), join(tmp, "web.db"), at_port);
  server = s.proc;
  return s.port;
}

function stop(proc) {
  return new Promise((done) => {
    if (!proc || proc.exitCode !== null) return done();
    proc.once("exit", () => done());
    proc.kill("SIGTERM");
  });
}
const stop_server = () => stop(server);

// A GET of the API with a token, parsed.
async function api_get(at_port, token, path) {
  const r = await fetch(`http://127.0.0.1:${at_port}${path}`, { headers: { Authorization: `Bearer ${token}` } });
  assert.equal(r.status, 200, `GET ${path}`);
  return r.json();
}

// The kiosk's buttons as [item, label], in the page's order.
const kiosk_buttons = (page) =>
  page.locator(".items .item").evaluateAll((bs) => bs.map((b) => [b.getAttribute("data-item"), b.textContent.trim()]));

const base = () => `http://127.0.0.1:${port}`;

// Every value the face's data-emotion took, in order: a MutationObserver sees each change
// (old values plus the current one), however fast the events come.
function record_emotions() {
  window.__emotions = [];
  new MutationObserver((records) => {
    for (const r of records) if (r.attributeName === "data-emotion") window.__emotions.push(r.oldValue);
  }).observe(document, { subtree: true, attributes: true, attributeOldValue: true, attributeFilter: ["data-emotion"] });
}
const emotions_seen = (page) =>
  page.evaluate(() => {
    const face = document.querySelector(".face-card .face");
    return [...window.__emotions, face ? face.getAttribute("data-emotion") : null].filter(Boolean);
  });

async function shot(page, name) {
  await page.screenshot({ path: join(SHOTS, `${name}.png`), fullPage: true });
}

before(async () => {
  assert.ok(existsSync(SERVER), `no situate-server at ${SERVER}`);
  assert.ok(
    existsSync(join(SOURCE, "web/dist/index.html")),
    "web/dist is not built: run make web (npm ci && npm run build in web/)",
  );
  mkdirSync(SHOTS, { recursive: true });
  write_fixtures();
  port = await start_server();
  context = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), "situate-chromium-")), {
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    chromiumSandbox: false,
    args: [
      "--headless",
      "--no-sandbox",
      "--disable-gpu",
      "--disable-quic",
      "--no-first-run",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
    ],
    viewport: { width: 1440, height: 1000 },
  });
  await context.addInitScript(record_emotions);
});

after(async () => {
  // How the pages looked at the end, pass or fail: the first thing to look at when one fails.
  for (const [page, name] of [
    [dash, "99-dashboard-at-end"],
    [kiosk, "99-kiosk-at-end"],
    [store_kiosk, "99-store-kiosk-at-end"],
  ])
    if (page && !page.isClosed()) await shot(page, name).catch(() => {});
  await context?.close();
  await stop_server();
  await stop(store?.proc);
  rmSync(tmp, { recursive: true, force: true });
});

// ---- The tests, in order: each builds on the one before ----------------------------------------

let dash = null;
let kiosk = null;
let store_kiosk = null;

test("the server serves both pages with the right types and caching", async () => {
  const root = await fetch(`${base()}/`);
  assert.equal(root.status, 200);
  assert.match(root.headers.get("content-type"), /^text\/html/);
  assert.equal(root.headers.get("cache-control"), "no-cache");
  const html = await root.text();
  const asset = /src="(\/assets\/[^"]+\.js)"/.exec(html)?.[1];
  assert.ok(asset, "the dashboard names a hashed script under /assets/");
  const js = await fetch(`${base()}${asset}`);
  assert.equal(js.status, 200);
  assert.match(js.headers.get("content-type"), /^text\/javascript/);
  assert.equal(js.headers.get("cache-control"), "public, max-age=31536000, immutable");
  const k = await fetch(`${base()}/kiosk`);
  assert.equal(k.status, 200);
  assert.match(await k.text(), /kiosk/i);
  const up = await fetch(`${base()}/%2e%2e/%2e%2e/etc/passwd`);
  assert.equal(up.status, 404);
  assert.equal((await up.json()).error.code, "not_found");
});

test("the operator signs in, and a reload keeps them signed in", async () => {
  dash = await context.newPage();
  await dash.goto(`${base()}/`);
  await dash.locator(".login-card").waitFor(WAIT);
  await shot(dash, "01-login");
  await dash.fill("input[name=token]", "not-the-token");
  await dash.click(".login-card button[type=submit]");
  await dash.locator(".login-card .error", { hasText: "not known" }).waitFor(WAIT);
  await dash.fill("input[name=token]", OPERATOR);
  await dash.click(".login-card button[type=submit]");
  await dash.locator(".conn[data-state=live]").waitFor(WAIT);
  assert.equal(await dash.evaluate(() => localStorage.getItem("situate.operator_token")), OPERATOR);
  await dash.reload();
  await dash.locator(".conn[data-state=live]").waitFor(WAIT);
  assert.equal(await dash.locator(".login-card").count(), 0, "no sign-in form after the reload");
  await dash.locator(".graph canvas").first().waitFor(WAIT); // the task graph is drawn
  assert.equal(await dash.getAttribute(".graph", "data-current"), "serve/wait");
  // The world view's places are the domain's, in its order.
  const places = (await api_get(port, OPERATOR, "/api/v1/domain")).places.map((p) => p.id);
  await dash.waitForFunction((n) => document.querySelectorAll(".aisle .spot").length === n, places.length, WAIT);
  assert.deepEqual(
    await dash.locator(".aisle .spot").evaluateAll((ss) => ss.map((x) => x.getAttribute("data-location"))),
    places,
  );
  assert.deepEqual(
    await dash.locator("table.places tbody tr").evaluateAll((rs) => rs.map((x) => x.getAttribute("data-location"))),
    places,
  );
});

test("the kiosk orders the paper's soda and follows it to delivered", async () => {
  kiosk = await context.newPage();
  await kiosk.setViewportSize({ width: 1100, height: 900 });
  await kiosk.goto(`${base()}/kiosk`);
  await kiosk.locator(".setup").waitFor(WAIT);
  await kiosk.fill(".setup input", KIOSK);
  await kiosk.click(".setup button[type=submit]");
  await kiosk.locator(".item[data-item=soda]").waitFor(WAIT);
  await shot(kiosk, "02-kiosk-menu");
  // One button per item of the domain's catalogue, in its order, with its label.
  const domain = await api_get(port, KIOSK, "/api/v1/domain");
  assert.deepEqual(
    domain.catalogue.map((i) => i.id),
    PAPER_ITEMS,
  );
  assert.deepEqual(
    await kiosk_buttons(kiosk),
    domain.catalogue.map((i) => [i.id, i.label]),
  );
  // Items of one category look alike: the same colour.
  const tint = (item) => kiosk.getAttribute(`.item[data-item=${item}]`, "style");
  assert.equal(await tint("soda"), await tint("beer"));
  // An item the store does not carry is refused in plain words that name what it does.
  await kiosk.fill(".typed input", "caviar");
  await kiosk.click(".typed button[type=submit]");
  const refusal = kiosk.locator(".menu .error", { hasText: "we do not have" });
  await refusal.waitFor(WAIT);
  assert.match(await refusal.textContent(), /You can order Soda, Beer, Soup, Cereal or Biscuits\./);
  await kiosk.click(".item[data-item=soda]");
  await kiosk.locator(".status[data-status=delivered]").waitFor(WAIT);
  assert.match(await kiosk.textContent(".status-title"), /Here you are/);
  assert.equal(await kiosk.getAttribute(".status .face", "data-emotion"), "happy");
  await shot(kiosk, "03-kiosk-delivered");
  // The token is remembered: a reload shows the order, not the set-up screen.
  await kiosk.reload();
  await kiosk.locator(".status[data-status=delivered]").waitFor(WAIT);
});

test("the dashboard's face went through surprise to happiness", async () => {
  await dash.waitForFunction(
    () => {
      const seen = [...window.__emotions, document.querySelector(".face-card .face")?.getAttribute("data-emotion")];
      return seen.lastIndexOf("happy") > seen.indexOf("surprise") && seen.includes("surprise");
    },
    null,
    WAIT,
  );
  const seen = await emotions_seen(dash);
  const surprise = seen.indexOf("surprise");
  assert.ok(surprise >= 0, `surprise shown: ${seen.join(" ")}`);
  assert.ok(seen.lastIndexOf("happy") > surprise, `happiness after surprise: ${seen.join(" ")}`);
  const reason = await dash.textContent("[data-role=emotion-reason]");
  assert.ok(reason.trim().length > 0, "a reason line under the face");
  await dash.locator(".order-table tr[data-status=delivered]").first().waitFor(WAIT);
  const why = await dash.locator(".order-table tr[data-status=delivered] .why").first().textContent();
  assert.doesNotMatch(why, /expectation|met by/, "an order's row says why in words, not the trace");
  assert.match(why, /Enjoy/, "the delivered order's sentence");
});

test("the cycle viewer shows the paper's diagnosis on the chosen path", async () => {
  const first = dash.locator(".cycle-item").last(); // newest first: the last is the run's first cycle
  await first.waitFor(WAIT);
  const id = await first.getAttribute("data-cycle");
  await first.click();
  await dash.locator(`.cycle-detail[data-cycle="${id}"] .tree-view[data-stage=diagnosis]`).waitFor(WAIT);
  const listed = await dash.locator(".chosen-path[data-stage=diagnosis] li").allTextContents();
  assert.deepEqual(listed, PAPER_DIAGNOSIS);
  // The highlighted nodes of the tree, read from the leaf up, are the same story.
  const chosen = await dash
    .locator(".tree[data-stage=diagnosis] .node[data-chosen=true]")
    .evaluateAll((ns) => ns.map((n) => n.getAttribute("data-label")));
  assert.deepEqual(chosen.reverse(), PAPER_DIAGNOSIS);
  const summary = await dash.locator(".stage-box[data-stage=diagnosis] li").allTextContents();
  assert.deepEqual(summary, PAPER_DIAGNOSIS);
  // Hover: score and values of a node.
  await dash.hover(".tree[data-stage=diagnosis] .node[data-chosen=true][data-label='move(shelf3)']");
  await dash.locator(".tooltip:not([hidden])", { hasText: "score" }).waitFor(WAIT);
  await shot(dash, "04-dashboard-diagnosis");
  await dash.click(".tab[data-stage=planning]");
  const plan = await dash.locator(".chosen-path[data-stage=planning] li").allTextContents();
  assert.deepEqual(plan, [
    "move(shelf1)",
    "search(soup)",
    "grasp(soup)",
    "move(shelf2)",
    "release(soup)",
    "search(soda)",
    "grasp(soda)",
    "move(customer)",
    "release(soda)",
  ]);
  await dash.hover(".tree[data-stage=planning] .node[data-chosen=true]");
  await dash.locator(".tooltip:not([hidden])", { hasText: "probability" }).waitFor(WAIT);
  await shot(dash, "05-dashboard-planning");
  assert.ok((await dash.locator(".timings .bar-group").count()) >= 2, "the history chart has a bar per cycle");
});

test("a help request pops up and is answered", async () => {
  // The only soda left with the first customer: the kiosk says so at once.
  await kiosk.click(".status button.big"); // order something else
  await kiosk.click(".item[data-item=soda]");
  await kiosk.locator(".error", { hasText: "no soda left" }).waitFor(WAIT);
  await shot(kiosk, "06-kiosk-out-of-stock");
  await dash.fill(".reset-form input", "nosoda");
  await dash.click(".reset-form button");
  await dash.locator(".topbar .meta", { hasText: "world nosoda" }).waitFor(WAIT);
  await kiosk.click(".item[data-item=soda]");
  const dialog = dash.locator("dialog.help-dialog[open]");
  await dialog.waitFor(WAIT);
  assert.match(await dialog.textContent(), /where\(soda\)/);
  assert.ok(
    (await dialog.locator("button[data-answer='at(soda,shelf2)']").count()) === 1,
    "a suggested at(soda,shelf2)",
  );
  assert.equal(await dash.getAttribute(".face-card .face", "data-emotion"), "fear");
  await shot(dash, "06-dashboard-help");
  await dialog.locator("button[data-answer=give_up]").click();
  await dash.locator("dialog.help-dialog").waitFor({ state: "detached", ...WAIT });
  await dash.locator(".help-banner").waitFor({ state: "detached", ...WAIT });
  await kiosk.locator(".status[data-status=failed]").waitFor(WAIT);
  assert.match(await kiosk.textContent(".status-title"), /Sorry/);
  await shot(kiosk, "07-kiosk-failed");
  const help = await (
    await fetch(`${base()}/api/v1/help`, { headers: { Authorization: `Bearer ${OPERATOR}` } })
  ).json();
  assert.equal(help.help[0].status, "answered");
  assert.equal(help.help[0].answer, "give_up");
});

test("the emergency stop engages and releases", async () => {
  await dash.click("button.estop");
  await dash.locator("button.estop[data-engaged=true]").waitFor(WAIT);
  await dash.click("button.estop");
  await dash.locator("button.estop[data-engaged=false]").waitFor(WAIT);
});

test("an operator cancels an order that waits in the queue", async () => {
  await dash.click("button.estop"); // nothing is served while the order waits
  await dash.locator("button.estop[data-engaged=true]").waitFor(WAIT);
  const placed = await fetch(`${base()}/api/v1/orders`, {
    method: "POST",
    headers: { Authorization: `Bearer ${KIOSK}`, "Content-Type": "application/json" },
    body: JSON.stringify({ item: "beer" }),
  });
  assert.equal(placed.status, 202);
  const order = await placed.json();
  assert.equal(order.queue.position, 1);
  const row = dash.locator(`tr[data-order="${order.id}"]`);
  await row.locator("button.cancel").click(WAIT);
  await dash.locator(`tr[data-order="${order.id}"][data-status=failed]`).waitFor(WAIT);
  assert.match(await dash.locator(`tr[data-order="${order.id}"] .why`).textContent(), /cancelled/);
  await dash.click("button.estop");
  await dash.locator("button.estop[data-engaged=false]").waitFor(WAIT);
});

test("the dashboard downloads the running run as MCAP", async () => {
  const { run_id } = await api_get(port, OPERATOR, "/api/v1/state");
  const [download] = await Promise.all([dash.waitForEvent("download", WAIT), dash.click("[data-role=download-mcap]")]);
  assert.equal(download.suggestedFilename(), `situate-run-${run_id}.mcap`);
  const bytes = readFileSync(await download.path());
  const magic = [0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a];
  assert.deepEqual([...bytes.subarray(0, 8)], magic, "an MCAP file: its leading magic");
  assert.deepEqual([...bytes.subarray(bytes.length - 8)], magic, "an MCAP file: its trailing magic");
  await dash.locator(".toast", { hasText: `situate-run-${run_id}.mcap` }).waitFor(WAIT);
});

test("the stream reconnects by itself after the server restarts", async () => {
  await stop_server();
  await dash.locator(".conn[data-state=waiting]").waitFor(WAIT);
  await shot(dash, "08-dashboard-offline");
  port = await start_server(port);
  await dash.locator(".conn[data-state=live]").waitFor(WAIT);
  assert.equal(await dash.locator(".login-card").count(), 0);
});

// ---- A store the paper does not have ----------------------------------------------------------

// situate-generate's store (shelf1..shelf4, item1..item6), whose catalogue leaves its last item
// out, and a world with every item on its category's shelf (the world file names only the
// domain's ids).
function write_store(dir, catalogue) {
  mkdirSync(dir, { recursive: true });
  execFileSync(
    GENERATE,
    [
      "--shelves",
      "4",
      "--items",
      "6",
      "--misplaced",
      "1",
      "--requests",
      "1",
      "--seed",
      "3",
      "--out",
      dir,
      "--template",
      join(SOURCE, "inference/domains/supermarket/domain.json"),
    ],
    { stdio: "pipe" },
  );
  const domain = JSON.parse(readFileSync(join(dir, "domain.json"), "utf8"));
  domain.catalogue = catalogue(domain.items.map((i) => i.id));
  writeFileSync(join(dir, "domain.json"), JSON.stringify(domain, null, 2));
  const home = Object.fromEntries(domain.categories.map((c) => [c.id, c.location]));
  const contents = Object.fromEntries(domain.locations.map((l) => [l.id, []]));
  for (const i of domain.items) contents[home[i.category]].push(i.id);
  const report = domain.items.map((i) => ({ item: i.id, at: home[i.category] }));
  writeFileSync(
    join(dir, "world.json"),
    JSON.stringify({ robot: { at: domain.robot.home }, contents, report, outcomes: "certain" }),
  );
  writeFileSync(
    join(dir, "config.json"),
    JSON.stringify({
      web_root: join(SOURCE, "web/dist"),
      domain: join(dir, "domain.json"),
      world: join(dir, "world.json"),
      step_delay_ms: 0,
    }),
  );
  return domain;
}

let store_domain = null;
const store_dir = () => join(tmp, "store");

test("a generated store's kiosk shows exactly its catalogue and orders an item the paper does not have", async () => {
  store_domain = write_store(store_dir(), (items) => items.slice(0, -1));
  store = await spawn_server(join(store_dir(), "config.json"), join(store_dir(), "store.db"));
  const domain = await api_get(store.port, KIOSK, "/api/v1/domain");
  assert.deepEqual(
    domain.catalogue.map((i) => i.id),
    store_domain.catalogue,
  );
  assert.ok(
    domain.catalogue.every((i) => !PAPER_ITEMS.includes(i.id)),
    "none of the paper's items",
  );

  store_kiosk = await context.newPage();
  await store_kiosk.setViewportSize({ width: 1100, height: 900 });
  await store_kiosk.goto(`http://127.0.0.1:${store.port}/kiosk`);
  await store_kiosk.locator(".setup").waitFor(WAIT); // another origin: the kiosk is set up again
  await store_kiosk.fill(".setup input", KIOSK);
  await store_kiosk.click(".setup button[type=submit]");
  await store_kiosk.locator(".items .item").first().waitFor(WAIT);
  assert.deepEqual(
    await kiosk_buttons(store_kiosk),
    domain.catalogue.map((i) => [i.id, i.label]),
  );
  await shot(store_kiosk, "09-store-kiosk-menu");

  // The item left out of the catalogue is refused, and the kiosk says what can be ordered.
  const left_out = store_domain.items.at(-1).id;
  await store_kiosk.fill(".typed input", left_out);
  await store_kiosk.click(".typed button[type=submit]");
  const refusal = store_kiosk.locator(".menu .error", { hasText: "we do not have" });
  await refusal.waitFor(WAIT);
  const said = await refusal.textContent();
  for (const i of domain.catalogue) assert.ok(said.includes(i.label), `the refusal names ${i.label}: ${said}`);

  // An order of one of its items, typed by its label: 202, and followed to delivered.
  const wanted = domain.catalogue[2];
  const [placed] = await Promise.all([
    store_kiosk.waitForResponse((r) => r.url().endsWith("/api/v1/orders") && r.request().method() === "POST"),
    (async () => {
      await store_kiosk.fill(".typed input", wanted.label.toUpperCase());
      await store_kiosk.click(".typed button[type=submit]");
    })(),
  ]);
  assert.equal(placed.status(), 202);
  assert.equal((await placed.json()).item, wanted.id);
  await store_kiosk.locator(`.status[data-item=${wanted.id}]`).waitFor(WAIT);
  await store_kiosk.locator(".status[data-status=delivered]").waitFor(WAIT);
  assert.match(await store_kiosk.textContent(".status-detail"), new RegExp(`your ${wanted.label.toLowerCase()}`));
  await shot(store_kiosk, "10-store-kiosk-delivered");
});

test("the generated store's dashboard lays out its places, and the world's facts when there are any", async () => {
  const page = await context.newPage();
  // The page must show the world's facts whenever the world carries them: the real response
  // goes through with facts set (a believed fact that is not true is marked).
  const believed = ["blocked(shelf2)", "wet(shelf4)"];
  await page.route("**/api/v1/world", async (route) => {
    const real = await route.fetch();
    const world = await real.json();
    await route.fulfill({
      response: real,
      json: { ...world, believed_facts: believed, true_facts: ["blocked(shelf2)"] },
    });
  });
  await page.goto(`http://127.0.0.1:${store.port}/`);
  await page.fill("input[name=token]", OPERATOR);
  await page.click(".login-card button[type=submit]");
  await page.locator(".conn[data-state=live]").waitFor(WAIT);
  const places = store_domain.locations.map((l) => l.id);
  await page.waitForFunction((n) => document.querySelectorAll(".aisle .spot").length === n, places.length, WAIT);
  assert.deepEqual(
    await page.locator(".aisle .spot").evaluateAll((ss) => ss.map((x) => x.getAttribute("data-location"))),
    places,
  );
  await page.locator(".world-facts [data-facts=believed_facts] .chip").first().waitFor(WAIT);
  assert.deepEqual(await page.locator(".world-facts .fact-list h4").allTextContents(), [
    "believed facts",
    "true facts",
  ]);
  assert.deepEqual(await page.locator(".world-facts [data-facts=believed_facts] .chip").allTextContents(), believed);
  assert.equal(
    await page.locator(".world-facts [data-facts=believed_facts] .chip.missing").textContent(),
    "wet(shelf4)",
  );
  assert.equal(
    await page.locator("table.places tr[data-location=shelf2] td.row-facts").textContent(),
    "blocked(shelf2)",
  );
  assert.equal(await page.locator("table.places tr[data-location=shelf4] td.row-facts").textContent(), "wet(shelf4)");
  assert.equal(await page.locator(".reset-form input").inputValue(), "world", "reset offers the running world");
  await shot(page, "11-store-dashboard");
  await page.close();
});

test("with an empty catalogue the kiosk says nothing can be ordered", async () => {
  await stop(store.proc);
  const domain = JSON.parse(readFileSync(join(store_dir(), "domain.json"), "utf8"));
  domain.catalogue = [];
  writeFileSync(join(store_dir(), "domain.json"), JSON.stringify(domain));
  store = await spawn_server(join(store_dir(), "config.json"), join(store_dir(), "store.db"), store.port);
  await store_kiosk.evaluate(() => localStorage.removeItem("situate.kiosk_order"));
  await store_kiosk.reload();
  await store_kiosk.locator(".menu[data-catalogue=empty]", { hasText: "Nothing can be ordered here" }).waitFor(WAIT);
  assert.equal(await store_kiosk.locator(".items .item, .typed").count(), 0, "no buttons and no typing");
  await shot(store_kiosk, "12-store-kiosk-empty");
  const r = await fetch(`http://127.0.0.1:${store.port}/api/v1/orders`, {
    method: "POST",
    headers: { Authorization: `Bearer ${KIOSK}`, "Content-Type": "application/json" },
    body: JSON.stringify({ item: store_domain.items[0].id }),
  });
  assert.equal(r.status, 400, "the server refuses it too");
  assert.equal((await r.json()).error.code, "unknown_item");
});
