// The bookkeeping of the tests in this folder: each check counted, a failed one printed as it
// fails, a condition waited for, and the summary line with the exit code.
const failures = [];
let passed = 0;

export function check(cond, what) {
  if (cond) passed++;
  else {
    failures.push(what);
    console.log("FAIL:", what);
  }
}

export function failed() {
  return failures.length > 0;
}

// Polls fn() every 100 ms until it returns something true (that value), or fails the check
// after `seconds` (undefined).
export async function until(what, fn, seconds = 60) {
  const end = Date.now() + seconds * 1000;
  for (;;) {
    const got = await fn();
    if (got) return got;
    if (Date.now() > end) {
      check(false, `${what} within ${seconds} s`);
      return undefined;
    }
    await new Promise((r) => setTimeout(r, 100));
  }
}

// "N passed, M failed", and the process's exit with 1 on any failure.
export function finish() {
  console.log(`${passed} passed, ${failures.length} failed`);
  process.exit(failures.length ? 1 : 0);
}
