// The running domain as the pages read it (GET /api/v1/domain): places, categories, items and
// the catalogue people may order from. The pages name no place and no item of their own:
// what they show comes from here, and how an item looks (colour, icon shape) is derived from
// its category, the same on every page and every day.

import type { components } from "./api_types";

// As the OpenAPI document has them (src/api_types.ts, generated).
export type DomainView = components["schemas"]["Domain"];
export type DomainItem = components["schemas"]["DomainItem"];
export type Place = DomainView["places"][number];

// A person's label for an id, as the server makes it: separators become spaces, the first
// letter a capital ("oat_milk" -> "Oat milk").
export function label_of(id: string): string {
  const words = id.split(/[_-]+/).filter(Boolean).join(" ");
  return words.charAt(0).toUpperCase() + words.slice(1);
}

// The label inside a sentence ("your oat milk").
export const in_words = (label: string): string => label.toLowerCase();

// FNV-1a, 32 bits: a stable hash of a name, the same in every browser.
export function hash(text: string): number {
  let h = 0x811c9dc5;
  for (let i = 0; i < text.length; i++) {
    h ^= text.charCodeAt(i);
    h = Math.imul(h, 0x01000193) >>> 0;
  }
  return h >>> 0;
}

// Readable on the kiosk's dark panels, and apart from one another.
export const PALETTE = [
  "#ff5d5d",
  "#ffb340",
  "#f4c542",
  "#7bd389",
  "#4cc9f0",
  "#7aa2ff",
  "#b58cff",
  "#ff7eb6",
  "#c98b52",
  "#3dd6c6",
];
// The generic package shapes the kiosk draws (kiosk.ts); none stands for a particular item.
export const SHAPES = ["can", "bottle", "bowl", "box", "disc", "jar"] as const;
export type Shape = (typeof SHAPES)[number];

// MurmurHash3's finaliser: every bit of the result depends on every bit of h, so names that
// differ in one letter (category1, category2) land far apart.
function mix(h: number): number {
  h ^= h >>> 16;
  h = Math.imul(h, 0x85ebca6b);
  h ^= h >>> 13;
  h = Math.imul(h, 0xc2b2ae35);
  h ^= h >>> 16;
  return h >>> 0;
}

// How items of a category look: a colour and a shape from the category's hash (different
// parts of it, so two categories of one colour may still differ in shape).
export function category_look(category: string): { colour: string; shape: Shape } {
  const h = mix(hash(category));
  return { colour: PALETTE[h % PALETTE.length], shape: SHAPES[Math.floor(h / PALETTE.length) % SHAPES.length] };
}

// The places in the domain's order: the world view's rows and the help answers' candidates.
export const place_ids = (d: DomainView | null): string[] => (d ? d.places.map((p) => p.id) : []);

// What a person typed, as the item to order: a catalogue entry by id or label, whatever the
// case and spacing; otherwise the words as an id ("Oat  Milk" -> "oat_milk").
export function typed_item(text: string, catalogue: DomainItem[]): string {
  const v = text.trim().toLowerCase().replace(/\s+/g, " ");
  const hit = catalogue.find((c) => c.id === v || c.label.toLowerCase() === v);
  return hit ? hit.id : v.replace(/ /g, "_");
}

// "A, B or C"; at most `max` names, then how many more there are.
export function list_in_words(labels: string[], max = 10): string {
  if (labels.length > max) return `${labels.slice(0, max).join(", ")} and ${labels.length - max} more`;
  if (labels.length <= 1) return labels.join("");
  return `${labels.slice(0, -1).join(", ")} or ${labels[labels.length - 1]}`;
}

// The kiosk's answer to an item it cannot order: it names what can be.
export function unknown_item_message(item: string, catalogue: DomainItem[]): string {
  if (!catalogue.length) return `Sorry, we do not have “${item}”. Nothing can be ordered here.`;
  return `Sorry, we do not have “${item}”. You can order ${list_in_words(catalogue.map((c) => c.label))}.`;
}
