// Judge your own function (the JavaScript form of `rayproof::trial`): hard
// cases in, your answers through, an exact verdict on each, a scorecard out.
//
//   import { load } from "./rayproof.mjs";
//   import * as trial from "./trial.mjs";
//   const rp = await load();
//   const card = trial.triangle(rp, myRayTriangle, { classes: ["vertex", "edge"], count: 200 });
//   assert.deepEqual(card, JSON.parse(readFileSync("snapshot.json")));  // a snapshot test
//
// Each function takes yours in the shape a renderer has it, asks the oracle
// for the cases `rayproof cases` writes (rp.caseLines), calls yours on each,
// judges every answer exactly as `rayproof judge` does (rp.judgeJson) and
// returns the scorecard, the same from run to run:
//
//   { test, claims, errors, verdicts: { verdict: n },
//     classes: { class: { claims, verdicts: { verdict: n } } },
//     failuresTotal, failures: [the first maxFailures] }
//
// A failure is { name, class, verdict, exactLocation (when the exact test
// hits), line }: `line` is the case with your answer as its claim, which
// `rayproof judge -` judges to the same verdict.
//
// Your function gets the case's numbers exactly (the f32 values the oracle
// decides on, as Numbers); a ray is { origin, dir, tmin, tmax }. A `t` you
// return is read as the case format reads a claim's decimal: rounded once
// to the nearest f32 (Math.fround your arithmetic to be judged on what an
// f32 renderer computes); a `t` that is not a finite number is an error
// failure. The conventions (`cull`, `tie`, `tmin_open`) are the format's
// defaults. A closest hit over a mesh file goes through the CLI
// (`rayproof cases --mesh`, ../js/renderers.mjs), which reads files.

const rayOf = (c) => ({
  origin: c.ray.origin,
  dir: c.ray.dir,
  tmin: c.tmin ?? 0,
  tmax: c.tmax ?? Infinity,
});

const hitAt = (t) => (t === null || t === undefined ? { hit: false } : { hit: true, t });

/** A claimed number as JSON text: non-finite ones as strings, for the judge to refuse. */
const number = (x) => (typeof x === "number" && !Number.isFinite(x) ? String(x) : x);

function run(rp, test, answer, { classes, count = 100, seed = 1, tUlps = 0, maxFailures = 10 } = {}) {
  const plan = { tests: [test], count, seed };
  if (classes !== undefined) plan.classes = classes;
  const card = {
    test,
    claims: 0,
    errors: 0,
    verdicts: {},
    classes: {},
    failuresTotal: 0,
    failures: [],
  };
  for (const line of rp.caseLines(plan)) {
    const c = rp.readCase(line);
    const claim = Object.fromEntries(Object.entries(answer(c)).map(([k, v]) => [k, number(v)]));
    const claimed = `${line.slice(0, -1)},"claim":${JSON.stringify(claim)}}`;
    const row = JSON.parse(rp.judgeJson(claimed, tUlps));
    const verdict = row.verdict ?? "error";
    if (verdict === "error") {
      card.errors += 1;
    } else {
      card.claims += 1;
      card.verdicts[verdict] = (card.verdicts[verdict] ?? 0) + 1;
      const cell = (card.classes[c.class] ??= { claims: 0, verdicts: {} });
      cell.claims += 1;
      cell.verdicts[verdict] = (cell.verdicts[verdict] ?? 0) + 1;
    }
    if (verdict !== "correct") {
      card.failuresTotal += 1;
      if (card.failures.length < maxFailures) {
        const f = { name: c.name, class: c.class, verdict };
        if (row.exact?.location) f.exactLocation = row.exact.location;
        f.line = claimed;
        card.failures.push(f);
      }
    }
  }
  // Keys in sorted order, so that the card is the same whatever the order
  // the classes came in.
  const sorted = (o) => Object.fromEntries(Object.entries(o).sort(([a], [b]) => (a < b ? -1 : 1)));
  card.verdicts = sorted(card.verdicts);
  card.classes = sorted(
    Object.fromEntries(Object.entries(card.classes).map(([k, v]) => [k, { ...v, verdicts: sorted(v.verdicts) }])),
  );
  return card;
}

/** `fn(ray, [a, b, c])` -> the hit's t or null, on the barycentric cases (closed triangle). */
export function triangle(rp, fn, options) {
  return run(rp, "barycentric", (c) => hitAt(fn(rayOf(c), c.triangle)), options);
}

/** `fn(ray, min, max)` -> the entry t (the larger of tnear and tmin) or null, on the slab cases. */
export function aabb(rp, fn, options) {
  return run(rp, "slab", (c) => hitAt(fn(rayOf(c), c.box.min, c.box.max)), options);
}

/** `fn(point, polygon)` -> inside (boundary points by the left-down tie rule), on the crossing cases. */
export function pointInPolygon(rp, fn, options) {
  return run(rp, "crossing", (c) => ({ hit: Boolean(fn(c.point, c.polygon)) }), options);
}

/** `fn(point, polygon)` -> the winding number, on the winding cases. */
export function windingNumber(rp, fn, options) {
  return run(
    rp,
    "winding",
    (c) => {
      const w = fn(c.point, c.polygon);
      return { hit: w !== 0, winding: w };
    },
    options,
  );
}

/** `fn(ray, center, radius)` -> the nearest t in the interval or null, on the sphere cases. */
export function sphere(rp, fn, options) {
  return run(rp, "sphere", (c) => hitAt(fn(rayOf(c), c.sphere.center, c.sphere.radius)), options);
}
