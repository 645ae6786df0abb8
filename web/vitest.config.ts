import { defineConfig } from "vitest/config";

// The test runner's own server on the loopback address, not on "localhost": a machine whose
// /etc/hosts does not name localhost (a bare chroot) still runs the tests.
export default defineConfig({
  server: { host: "127.0.0.1" },
  test: { include: ["tests/unit/**/*.test.ts"], environment: "node" },
});
