import { load } from "../rayproof.mjs";

const rp = await load(); // the .wasm next to rayproof.mjs, or in target/

// A ray straight through the edge a-b of the triangle: exactly.
const kase = {
  query: "barycentric",
  ray: { origin: [0.5, 0, -1], dir: [0, 0, 1] },
  triangle: [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
};
const { exact } = rp.exact(kase);
console.log(exact.hit, exact.t_f32, exact.location);

// A renderer that missed it, judged.
console.log(rp.judge({ ...kase, claim: { hit: false } }).verdict);

// The hard cases, as rayproof cases writes them (coordinates exact).
const mesh = rp.cases({ tests: "barycentric", classes: "mesh_edge", count: 1 });
console.log(mesh.length, mesh[0].group);
