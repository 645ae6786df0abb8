// The pages' logic without a browser: reconnect backoff, the face's expressions, the tree
// layout, the store's disagreements and facts, help answers, the task graph's elements, and
// what the pages make of the domain (labels, looks by category, typed items).
import { describe, expect, test } from "vitest";
import { attachment_filename, type TreeNode } from "../../src/api";
import { chosen_neighbourhood } from "../../src/cycle_view";
import {
  category_look,
  type DomainView,
  hash,
  label_of,
  list_in_words,
  PALETTE,
  place_ids,
  SHAPES,
  typed_item,
  unknown_item_message,
} from "../../src/domain";
import { EMOTIONS, face_params, mix } from "../../src/face";
import { answer_example, help_answers, help_item, help_question } from "../../src/help";
import { fact_lists, location_rows, term_args } from "../../src/store_view";
import { backoff_ms, stream_url } from "../../src/stream";
import { task_elements } from "../../src/task_graph";
import { format_value, layout_tree } from "../../src/tree";

describe("downloads", () => {
  test("the file is named as the server's Content-Disposition says, a plain name only", () => {
    expect(attachment_filename('attachment; filename="situate-run-3.mcap"', "x")).toBe("situate-run-3.mcap");
    expect(attachment_filename("attachment; filename=run.mcap", "x")).toBe("run.mcap");
    expect(attachment_filename("attachment; filename*=UTF-8''r%C3%BCn.mcap", "x")).toBe("rün.mcap");
    expect(attachment_filename(null, "fallback.mcap")).toBe("fallback.mcap");
    expect(attachment_filename('attachment; filename="../etc/passwd"', "f")).toBe("f");
    expect(attachment_filename('attachment; filename=".hidden"', "f")).toBe("f");
  });
});

describe("stream", () => {
  test("backoff doubles from half a second up to fifteen", () => {
    expect([0, 1, 2, 3, 4, 5, 6, 50].map((a) => backoff_ms(a))).toEqual([
      500, 1000, 2000, 4000, 8000, 15000, 15000, 15000,
    ]);
  });
  test("jitter only shortens the wait, by at most a fifth", () => {
    expect(backoff_ms(3, 0.999)).toBeGreaterThan(0.8 * 4000 - 1);
    expect(backoff_ms(3, 0.999)).toBeLessThan(4000);
  });
  test("the token goes in the query, escaped; https pages use wss", () => {
    expect(stream_url({ protocol: "http:", host: "127.0.0.1:8080" }, "a b&c")).toBe(
      "ws://127.0.0.1:8080/api/v1/stream?token=a%20b%26c",
    );
    expect(stream_url({ protocol: "https:", host: "robot.example" }, "t")).toBe(
      "wss://robot.example/api/v1/stream?token=t",
    );
  });
});

describe("face", () => {
  test("every expression differs from neutral, and more with intensity", () => {
    const rest = face_params("neutral", 0);
    for (const e of EMOTIONS.filter((x) => x !== "neutral")) {
      const dist = (i: number) =>
        Object.entries(face_params(e, i)).reduce((a, [k, v]) => a + Math.abs(v - rest[k as keyof typeof rest]), 0);
      expect(dist(0.2)).toBeGreaterThan(0);
      expect(dist(1)).toBeGreaterThan(dist(0.2));
    }
  });
  test("a smile curves up, sadness down, surprise opens the mouth and the eyes", () => {
    expect(face_params("happy", 1).mouth_curve).toBeGreaterThan(0.5);
    expect(face_params("sad", 1).mouth_curve).toBeLessThan(-0.5);
    expect(face_params("surprise", 1).mouth_open).toBeGreaterThan(0.8);
    expect(face_params("surprise", 1).eye_open).toBeGreaterThan(1.2);
    expect(face_params("angry", 1).brow_tilt).toBeGreaterThan(5);
    expect(face_params("fear", 1).brow_tilt).toBeLessThan(-5);
  });
  test("mix goes from one expression to the other", () => {
    const a = face_params("neutral", 0);
    const b = face_params("happy", 1);
    expect(mix(a, b, 0)).toEqual(a);
    expect(mix(a, b, 1)).toEqual(b);
    expect(mix(a, b, 0.5).mouth_curve).toBeCloseTo((a.mouth_curve + b.mouth_curve) / 2);
  });
});

const node = (id: number, parent: number | null, label = `n${id}`, chosen = false): TreeNode => ({
  id,
  parent,
  label,
  score: id,
  complete: false,
  chosen,
});

describe("tree", () => {
  test("leaves take one row each, parents sit in the middle of their children", () => {
    const { placed, rows, depth } = layout_tree([node(0, null), node(1, 0), node(2, 0), node(3, 1), node(4, 1)]);
    const at = new Map(placed.map((p) => [p.node.id, p]));
    expect(rows).toBe(3);
    expect(depth).toBe(2);
    expect(at.get(3)!.row).toBe(0);
    expect(at.get(4)!.row).toBe(1);
    expect(at.get(1)!.row).toBe(0.5);
    expect(at.get(2)!.row).toBe(2);
    expect(at.get(0)!.row).toBe(1.25);
    expect(at.get(3)!.depth).toBe(2);
  });
  test("a forest and a deep chain lay out without recursion limits", () => {
    const chain = Array.from({ length: 5000 }, (_, i) => node(i, i ? i - 1 : null));
    expect(layout_tree(chain).depth).toBe(4999);
    expect(layout_tree([node(0, null), node(1, null), node(2, 1)]).rows).toBe(2);
  });
  test("only the chosen path and its alternatives by default", () => {
    const t = {
      nodes: [node(0, null, "a", true), node(1, 0, "b", true), node(2, 0), node(3, 2), node(4, 1)],
      chosen_path: [0, 1],
      total_nodes: 5,
      shown_nodes: 5,
      truncated: false,
    };
    expect(chosen_neighbourhood(t).nodes.map((n) => n.id)).toEqual([0, 1, 2, 4]);
  });
  test("probabilities read as percentages", () => {
    expect(format_value("probability", 0.505335)).toBe("50.5 %");
    expect(format_value("score", 14)).toBe("14");
    expect(format_value("time", null)).toBe("–");
  });
});

describe("store", () => {
  test("the paper's first failure at shelf1: soda missing, soup unexpected", () => {
    const rows = location_rows(
      {
        believed: [
          { at: "shelf1", item: "soda" },
          { at: "shelf1", item: "beer" },
          { at: "shelf2", item: "soup" },
        ],
        observed: [{ at: "shelf1", seen: ["soup", "beer"] }],
        true: { shelf1: ["soup", "beer"], shelf2: ["cereal"] },
        robot_at: "shelf1",
      },
      ["customer", "shelf1", "shelf2"],
    );
    expect(rows.map((r) => r.location)).toEqual(["customer", "shelf1", "shelf2"]);
    const s1 = rows[1];
    expect(s1.missing).toEqual(["soda"]);
    expect(s1.unexpected).toEqual(["soup"]);
    expect(rows[2].observed).toBeNull();
    expect(rows[2].missing).toEqual([]);
    expect(rows[2].truth).toEqual(["cereal"]);
  });
  test("the latest observation of a place wins; no truth for a real robot", () => {
    const rows = location_rows({
      believed: [],
      observed: [
        { at: "shelf1", seen: ["soda"] },
        { at: "shelf1", seen: [] },
      ],
      true: null,
    });
    expect(rows[0].observed).toEqual([]);
    expect(rows[0].truth).toBeNull();
    expect(rows[0].facts).toEqual([]);
  });
  test("a world with facts: each row has the facts that name its place", () => {
    const w = {
      believed: [],
      observed: [],
      believed_facts: ["puddle(door)", "rain", "wet(floor,door)", "at(mop,closet)"],
    };
    const rows = location_rows(w, ["door", "closet", "kitchen"]);
    expect(rows.map((r) => [r.location, r.facts])).toEqual([
      ["door", ["puddle(door)", "wet(floor,door)"]],
      ["closet", ["at(mop,closet)"]],
      ["kitchen", []],
    ]);
    expect(fact_lists(w)).toEqual([
      { key: "believed_facts", title: "believed facts", facts: w.believed_facts, marks: {} },
    ]);
  });
  test("believed and true facts are listed apart, their disagreements marked", () => {
    const w = { believed_facts: ["puddle(door)", "closed(door)"], true_facts: ["puddle(door)", "broken(pipe)"] };
    const lists = fact_lists(w);
    expect(lists.map((l) => l.title)).toEqual(["believed facts", "true facts"]);
    expect(lists[0].marks).toEqual({ "closed(door)": "missing" });
    expect(lists[1].marks).toEqual({ "broken(pipe)": "unexpected" });
    expect(location_rows(w, ["door"])[0].facts).toEqual(["puddle(door)", "closed(door)"]);
    expect(fact_lists({ believed_facts: ["a"] })[0].marks).toEqual({});
    expect(fact_lists({})).toEqual([]);
  });
  test("a term's top-level arguments", () => {
    expect(term_args("puddle(door)")).toEqual(["door"]);
    expect(term_args("at(a, f(b,c))")).toEqual(["a", "f(b,c)"]);
    expect(term_args("rain")).toEqual([]);
    expect(term_args("p()")).toEqual([]);
  });
});

// The paper's supermarket as GET /api/v1/domain gives it.
const SUPERMARKET: DomainView = {
  name: "supermarket",
  description: "",
  home: "customer",
  arms: ["right", "left"],
  places: ["customer", "shelf1", "shelf2", "shelf3", "warehouse"].map((id, i) => ({
    id,
    position: [i, 0] as [number, number],
  })),
  categories: [
    { id: "drinks", place: "shelf1" },
    { id: "food", place: "shelf2" },
    { id: "bread", place: "shelf3" },
  ],
  items: [
    { id: "soda", category: "drinks", label: "Soda" },
    { id: "beer", category: "drinks", label: "Beer" },
    { id: "soup", category: "food", label: "Soup" },
  ],
  catalogue: [
    { id: "soda", category: "drinks", label: "Soda" },
    { id: "soup", category: "food", label: "Soup" },
  ],
};

describe("help", () => {
  test("where(soda) suggests each place but the robot's home, then giving up", () => {
    expect(help_item("where(soda)")).toBe("soda");
    expect(help_answers("where(soda)", {}, SUPERMARKET)).toEqual([
      "at(soda,shelf1)",
      "at(soda,shelf2)",
      "at(soda,shelf3)",
      "at(soda,warehouse)",
      "give_up",
    ]);
    expect(help_answers("something(else)", {}, SUPERMARKET)).toEqual(["give_up"]);
  });
  test("places the world names are suggested too; without a domain only those", () => {
    expect(help_answers("where(soda)", { true: { backroom: [] } }, SUPERMARKET)).toContain("at(soda,backroom)");
    expect(help_answers("where(x)", { true: { a: [], b: [] } }, null)).toEqual(["at(x,a)", "at(x,b)", "give_up"]);
  });
  test("the question and the example answer are in the domain's words", () => {
    expect(help_question("where(soda)", SUPERMARKET)).toBe("Where is the soda?");
    expect(help_question("where(oat_milk)", null)).toBe("Where is the oat milk?");
    expect(help_question("check(robot)", SUPERMARKET)).toBe("The robot asks:");
    expect(answer_example("where(soup)", SUPERMARKET)).toBe("at(soup,shelf1) or give_up");
    expect(answer_example("check(robot)", SUPERMARKET)).toBe("at(soda,shelf1) or give_up");
    expect(answer_example("check(robot)", null)).toBe("give_up");
  });
});

describe("domain", () => {
  test("labels: separators become spaces, the first letter a capital (as the server's)", () => {
    expect(label_of("tomato_soup")).toBe("Tomato soup");
    expect(label_of("soda")).toBe("Soda");
    expect(label_of("item3")).toBe("Item3");
    expect(label_of("shelf-2")).toBe("Shelf 2");
    expect(label_of("oat__milk_")).toBe("Oat milk");
    expect(label_of("")).toBe("");
  });
  test("the hash is FNV-1a: stable, 32 bits", () => {
    expect(hash("")).toBe(0x811c9dc5);
    expect(hash("a")).toBe(0xe40c292c);
    expect(hash("foobar")).toBe(0xbf9cf968);
  });
  test("a category's look is the same every time, from the palette and the shapes", () => {
    for (const c of ["drinks", "food", "bread", "category1", "category2", "tins"]) {
      const look = category_look(c);
      expect(look).toEqual(category_look(c));
      expect(PALETTE).toContain(look.colour);
      expect(SHAPES).toContain(look.shape);
    }
    // Many categories spread over the palette and the shapes, not onto one of each.
    const looks = Array.from({ length: 40 }, (_, i) => category_look(`category${i + 1}`));
    expect(new Set(looks.map((l) => l.colour)).size).toBeGreaterThan(5);
    expect(new Set(looks.map((l) => l.shape)).size).toBeGreaterThan(3);
  });
  test("places in the domain's order; none before the domain is read", () => {
    expect(place_ids(SUPERMARKET)).toEqual(["customer", "shelf1", "shelf2", "shelf3", "warehouse"]);
    expect(place_ids(null)).toEqual([]);
  });
  test("a typed item: by id or label whatever the case; other words become an id", () => {
    const catalogue = [...SUPERMARKET.catalogue, { id: "tomato_soup", category: "food", label: "Tomato soup" }];
    expect(typed_item("  Soda ", catalogue)).toBe("soda");
    expect(typed_item("TOMATO   soup", catalogue)).toBe("tomato_soup");
    expect(typed_item("tomato_soup", catalogue)).toBe("tomato_soup");
    expect(typed_item("Caviar Royal", catalogue)).toBe("caviar_royal");
  });
  test("an unknown item's message names what can be ordered", () => {
    expect(unknown_item_message("caviar", SUPERMARKET.catalogue)).toBe(
      "Sorry, we do not have “caviar”. You can order Soda or Soup.",
    );
    expect(unknown_item_message("caviar", [])).toBe("Sorry, we do not have “caviar”. Nothing can be ordered here.");
    expect(list_in_words(["A"])).toBe("A");
    expect(list_in_words(["A", "B", "C"])).toBe("A, B or C");
    expect(list_in_words(["A", "B", "C", "D"], 2)).toBe("A, B and 2 more");
  });
});

describe("task graph", () => {
  test("situations inside their task, arcs by expectation, embedded tasks linked", () => {
    const els = task_elements({
      main: "serve",
      tasks: [
        {
          id: "serve",
          initial: "wait",
          situations: [
            { id: "wait", kind: "listening", arcs: [{ expect: "request(I)", next: "fetch" }] },
            { id: "fetch", kind: "embedded", task: "fetch_item", arcs: [{ expect: "delivered(Item)", next: "wait" }] },
          ],
        },
        { id: "fetch_item", initial: "locate", situations: [{ id: "locate", kind: "speech" }] },
      ],
    });
    const ids = els.map((e) => e.data.id);
    expect(ids).toContain("serve/wait");
    expect(els.find((e) => e.data.id === "serve/fetch")!.data.parent).toBe("task:serve");
    expect(els.find((e) => e.data.id === "arc:serve/wait/0")!.data).toMatchObject({
      source: "serve/wait",
      target: "serve/fetch",
      label: "request(I)",
    });
    expect(els.find((e) => e.data.id === "embeds:serve/fetch")!.data.target).toBe("fetch_item/locate");
  });
});
