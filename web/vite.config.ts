// Two pages: / (the operator dashboard) and /kiosk (the customer kiosk), served by
// situate-server from dist/. `npm run dev` proxies the API to a server on :8080.
// Vite 6 with Rollup: it runs on Debian 12's Node.js 18 (import.meta.dirname needs 20.11).
import { fileURLToPath } from "node:url";
import { defineConfig } from "vite";

const here = (file: string) => fileURLToPath(new URL(file, import.meta.url));

export default defineConfig({
  build: {
    outDir: "dist",
    emptyOutDir: true,
    sourcemap: true,
    // Cytoscape is most of the dashboard's script; one file is fine for a page served locally.
    chunkSizeWarningLimit: 800,
    rollupOptions: {
      input: {
        dashboard: here("index.html"),
        kiosk: here("kiosk.html"),
      },
    },
  },
  server: {
    proxy: {
      "/api": { target: "http://127.0.0.1:8080", ws: true },
    },
  },
});
