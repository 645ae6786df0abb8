// Two pages: / (the operator dashboard) and /kiosk (the customer kiosk), served by
// situate-server from dist/. `npm run dev` proxies the API to a server on :8080.
import { resolve } from "node:path";
import { defineConfig } from "vite";

export default defineConfig({
  build: {
    outDir: "dist",
    emptyOutDir: true,
    sourcemap: true,
    // Cytoscape is most of the dashboard's script; one file is fine for a page served locally.
    chunkSizeWarningLimit: 800,
    rolldownOptions: {
      // The plugin-timing report is noise on a shared build machine.
      checks: { bundlerTimings: false },
      input: {
        dashboard: resolve(import.meta.dirname, "index.html"),
        kiosk: resolve(import.meta.dirname, "kiosk.html"),
      },
    },
  },
  server: {
    proxy: {
      "/api": { target: "http://127.0.0.1:8080", ws: true },
    },
  },
});
