// The help-recovery protocol's answers: the robot asks where(Item); the operator answers with
// a ground fact at(Item,Location) or give_up.
import type { WorldView } from "./store_view";

export function help_item(question: string): string | null {
  const m = /^where\(([a-z][a-z0-9_-]*)\)$/.exec(question.trim());
  return m ? m[1] : null;
}

// One suggestion per place the item could be (not the customer point), then give_up.
export function help_answers(question: string, world: WorldView, locations: string[]): string[] {
  const item = help_item(question);
  if (!item) return ["give_up"];
  const places = new Set(locations);
  for (const k of Object.keys(world.true ?? {})) places.add(k);
  places.delete("customer");
  return [...[...places].map((l) => `at(${item},${l})`), "give_up"];
}
