// Tokens are remembered in localStorage, one key per role, so a reload stays signed in.
export type Role = "operator" | "kiosk";

const key = (role: Role) => `situate.${role}_token`;

export function load_token(role: Role): string {
  try {
    return localStorage.getItem(key(role)) ?? "";
  } catch {
    return "";
  }
}

export function save_token(role: Role, token: string): void {
  try {
    localStorage.setItem(key(role), token);
  } catch {
    /* private mode: the token lives for this page only */
  }
}

export function forget_token(role: Role): void {
  try {
    localStorage.removeItem(key(role));
  } catch {
    /* nothing stored */
  }
}
