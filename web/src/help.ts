// The help-recovery protocol's answers: the robot asks where(Item); the operator answers with
// a ground fact at(Item,Place) or give_up. The places and items are the domain's.
import { type DomainView, in_words, label_of } from "./domain";
import type { WorldView } from "./store_view";

export function help_item(question: string): string | null {
  const m = /^where\(([a-z][a-z0-9_-]*)\)$/.exec(question.trim());
  return m ? m[1] : null;
}

// One suggestion per place the item could be, in the domain's order (then any other place the
// world names), never the robot's home, where it serves people; then give_up.
export function help_answers(question: string, world: WorldView, domain: DomainView | null): string[] {
  const item = help_item(question);
  if (!item) return ["give_up"];
  const places = new Set((domain?.places ?? []).map((p) => p.id));
  for (const k of Object.keys(world.true ?? {})) places.add(k);
  if (domain?.home) places.delete(domain.home);
  return [...[...places].map((l) => `at(${item},${l})`), "give_up"];
}

// What the robot asks, in words: "Where is the oat milk?" for an item of the domain.
export function help_question(question: string, domain: DomainView | null): string {
  const item = help_item(question);
  if (!item) return "The robot asks:";
  const known = domain?.items.find((i) => i.id === item);
  return `Where is the ${in_words(known?.label ?? label_of(item))}?`;
}

// An example answer for the free-text field, from the domain: at(<an item>,<a place>) or give_up.
export function answer_example(question: string, domain: DomainView | null): string {
  const item = help_item(question) ?? domain?.items[0]?.id;
  const place = domain?.places.find((p) => p.id !== domain.home)?.id ?? domain?.places[0]?.id;
  return item && place ? `at(${item},${place}) or give_up` : "give_up";
}
