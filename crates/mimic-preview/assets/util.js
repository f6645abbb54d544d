// Small helpers shared by the page's modules.

/** Colours of the parameters, in order. */
export const PALETTE = [
  "#7aa2ff", "#ffb454", "#59d499", "#ff6b9a", "#c792ea", "#4fd6e0",
  "#f78c6c", "#d4e157", "#a1887f", "#90a4ae", "#ff8a65", "#81c784",
];

/** The colour of parameter number `i`. */
export function colour(i) {
  return PALETTE[i % PALETTE.length];
}

/** A time in seconds, shortest: 12, 12.5, 12.345. */
export function seconds(t, digits = 3) {
  if (!Number.isFinite(t)) return "–";
  const s = t.toFixed(digits);
  return s.includes(".") ? s.replace(/\.?0+$/, "") : s;
}

/** A value for the legend. */
export function value(v) {
  if (!Number.isFinite(v)) return "–";
  const a = Math.abs(v);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(2);
  return v.toFixed(a >= 100 ? 1 : 4);
}

/**
 * The value at `t` of a track stored as [t0, v0, t1, v1, ...], linear
 * between samples; at a jump (two samples at one time) the later one.
 */
export function sampleAt(track, t) {
  const n = track.length >> 1;
  if (n === 0) return NaN;
  if (t <= track[0]) return track[1];
  if (t >= track[2 * (n - 1)]) return track[2 * n - 1];
  let lo = 0, hi = n - 1;
  // Last index with time <= t.
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (track[2 * mid] <= t) lo = mid; else hi = mid - 1;
  }
  const t0 = track[2 * lo], v0 = track[2 * lo + 1];
  const t1 = track[2 * lo + 2], v1 = track[2 * lo + 3];
  if (t1 === undefined || t1 <= t0) return v0;
  return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
}

/** The first index of samples with time >= t. */
export function firstAtOrAfter(track, t) {
  let lo = 0, hi = track.length >> 1;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (track[2 * mid] < t) lo = mid + 1; else hi = mid;
  }
  return lo;
}

/** GET a JSON document relative to the page. */
export async function getJSON(path) {
  const response = await fetch(path, { cache: "no-store" });
  if (!response.ok) throw new Error(`${path}: ${response.status}`);
  return response.json();
}

/** A scheduler that runs the function it was last given in the next
 *  animation frame: many calls in one frame run once. */
export function nextFrame() {
  let pending = null;
  return (run) => {
    const first = pending === null;
    pending = run;
    if (first) {
      requestAnimationFrame(() => {
        const due = pending;
        pending = null;
        due();
      });
    }
  };
}

/** A canvas sized to its box at the device's pixel ratio; returns its context. */
export function fitCanvas(canvas, width, height) {
  const ratio = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.floor(width)), h = Math.max(1, Math.floor(height));
  if (canvas.width !== Math.round(w * ratio) || canvas.height !== Math.round(h * ratio)) {
    canvas.width = Math.round(w * ratio);
    canvas.height = Math.round(h * ratio);
    canvas.style.width = `${w}px`;
    canvas.style.height = `${h}px`;
  }
  const ctx = canvas.getContext("2d");
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  return ctx;
}

/** Tick spacing for a time axis: about one tick per `pixels`. */
export function tickStep(secondsPerPixel, pixels = 90) {
  const raw = secondsPerPixel * pixels;
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 5, 10]) if (raw <= m * p) return m * p;
  return 10 * p;
}

/** Escapes text for HTML. */
export function escapeHTML(s) {
  return s.replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]);
}
