// vitest/config's defineConfig is Vite's, typed to also accept the `test` section.
import { defineConfig } from 'vitest/config';

// `npm run dev` serves the client with hot reload and forwards /ws to a running `bolyai serve`
// (BOLYAI_DEV_SERVER, default http://127.0.0.1:8080).
const devServer = process.env['BOLYAI_DEV_SERVER'] ?? 'http://127.0.0.1:8080';

export default defineConfig({
  // The C++ server serves web/dist at "/", so every asset path must be relative ("./assets/...").
  base: './',
  build: {
    outDir: 'dist',
    emptyOutDir: true,
    target: 'es2022',
  },
  server: {
    proxy: { '/ws': { target: devServer, ws: true } },
  },
  test: {
    include: ['test/**/*.test.ts'],
    environment: 'node',
  },
});
