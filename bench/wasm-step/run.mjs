// node run.mjs FILE.wasm [RUN]: the wasm side of src/main.rs, the same line.
import { readFileSync } from 'node:fs';

const [file, which = '0'] = process.argv.slice(2);
const { instance } = await WebAssembly.instantiate(readFileSync(file), {});
const e = instance.exports;
if (e.setup(Number(which)) !== 0) throw new Error(`no run ${which} (0-3)`);
const BATCH = 20000, BATCHES = 25;
e.run(5 * BATCH);
const ns = [];
for (let i = 0; i < BATCHES; i++) {
  const t0 = performance.now();
  e.run(BATCH);
  ns.push((performance.now() - t0) * 1e6 / BATCH);
}
ns.sort((a, b) => a - b);
const pair = (f) => { f(100000); const t0 = performance.now(); f(1000000); return (performance.now() - t0); };
console.log(`wasm run ${which}: step median ${ns[BATCHES >> 1].toFixed(0)} ns, best ${ns[0].toFixed(0)} ns ` +
  `(${(1e3 / ns[0]).toFixed(3)} M steps/s); sin_cos std ${pair(e.std_sin_cos).toFixed(1)} ns, libm ${pair(e.libm_sincos).toFixed(1)} ns`);
