// The curves, as in the paper's Figure 1: per parameter a lane with its
// blended track, and on demand each action's own curve labelled by its
// source line. The y-range of a lane is the profile's.

import { fitCanvas, firstAtOrAfter, nextFrame, seconds, tickStep, value } from "./util.js";
import { PAD } from "./timeline.js";

const AXIS = 20;
const MIN_LANE = 64;

export class Curves {
  constructor(host, view, hooks) {
    this.host = host; this.view = view; this.hooks = hooks;
    this.scheduled = nextFrame();
    this.canvas = host.querySelector("canvas");
    this.spacer = host.querySelector(".spacer");
    this.page = null; this.colours = new Map();
    this.tracks = []; this.actions = []; this.highlight = new Set();
    host.addEventListener("scroll", () => this.draw(), { passive: true });
    this.bindPointer();
  }

  setPage(page, colours) { this.page = page; this.colours = colours; this.layout(); }
  /** The tracks to draw: per parameter a Float64Array [t0, v0, ...]. */
  setTracks(tracks) { this.tracks = tracks; this.draw(); }
  setActions(curves) { this.actions = curves; this.draw(); }
  setHighlight(set) { this.highlight = new Set(set); this.draw(); }

  laneHeight() {
    const n = this.page ? Math.max(1, this.page.parameters.length) : 1;
    return Math.max(MIN_LANE, Math.floor((this.host.clientHeight - AXIS) / n));
  }

  layout() {
    const n = this.page ? this.page.parameters.length : 0;
    const total = n * this.laneHeight() + AXIS;
    this.spacer.style.height = `${Math.max(0, total - this.host.clientHeight)}px`;
    this.draw();
  }

  bindPointer() {
    const c = this.canvas;
    let drag = null;
    const localX = (ev) => ev.clientX - c.getBoundingClientRect().left;
    c.addEventListener("pointerdown", (ev) => {
      c.setPointerCapture(ev.pointerId);
      drag = { x: localX(ev), t0: this.view.t0, moved: false };
    });
    c.addEventListener("pointermove", (ev) => {
      if (!drag) return;
      const x = localX(ev);
      if (Math.abs(x - drag.x) > 3) drag.moved = true;
      if (drag.moved) {
        this.host.classList.add("panning");
        const dt = (drag.x - x) * this.view.secondsPerPixel();
        this.view.set(drag.t0 + dt, drag.t0 + dt + (this.view.t1 - this.view.t0));
      }
    });
    c.addEventListener("pointerup", (ev) => {
      if (drag && !drag.moved) this.hooks.seek(this.view.t(localX(ev)));
      drag = null; this.host.classList.remove("panning");
    });
    c.addEventListener("pointercancel", () => { drag = null; this.host.classList.remove("panning"); });
    c.addEventListener("wheel", (ev) => {
      if (ev.ctrlKey || ev.metaKey || ev.altKey) {
        ev.preventDefault();
        this.view.zoom(Math.exp(ev.deltaY * 0.002), this.view.t(localX(ev)));
      } else if (ev.shiftKey || Math.abs(ev.deltaX) > Math.abs(ev.deltaY)) {
        ev.preventDefault();
        this.view.pan((ev.deltaX || ev.deltaY) * this.view.secondsPerPixel());
      }
    }, { passive: false });
  }

  /** Draws in the next frame; many calls in one frame draw once. */
  draw() {
    this.scheduled(() => this.drawNow());
  }

  drawNow() {
    const w = this.host.clientWidth, h = this.host.clientHeight;
    const ctx = fitCanvas(this.canvas, w, h);
    ctx.fillStyle = "#0f1218";
    ctx.fillRect(0, 0, w, h);
    if (!this.page) return;
    const v = this.view, lane = this.laneHeight(), scroll = this.host.scrollTop;
    const step = tickStep(v.secondsPerPixel());
    ctx.strokeStyle = "#1b2130"; ctx.lineWidth = 1;
    ctx.beginPath();
    for (let t = Math.ceil(v.t0 / step) * step; t <= v.t1; t += step) {
      const x = Math.round(v.x(t)) + 0.5;
      ctx.moveTo(x, 0); ctx.lineTo(x, h - AXIS);
    }
    ctx.stroke();
    const params = this.page.parameters;
    ctx.save();
    ctx.beginPath(); ctx.rect(0, 0, w, h - AXIS); ctx.clip();
    for (let i = 0; i < params.length; i++) {
      const top = i * lane - scroll;
      if (top > h || top + lane < 0) continue;
      this.drawLane(ctx, i, top, lane, w);
    }
    ctx.restore();
    // Time axis.
    ctx.fillStyle = "#131823"; ctx.fillRect(0, h - AXIS, w, AXIS);
    ctx.fillStyle = "#8491a7"; ctx.font = "10px ui-monospace, 'DejaVu Sans Mono', monospace";
    ctx.textBaseline = "middle";
    for (let t = Math.ceil(v.t0 / step) * step; t <= v.t1 + 1e-9; t += step) {
      ctx.fillText(`${seconds(t, 3)} s`, Math.round(v.x(t)) + 3, h - AXIS / 2);
    }
  }

  drawLane(ctx, i, top, lane, w) {
    const p = this.page.parameters[i];
    const c = this.colours.get(p.name) || "#7aa2ff";
    const v = this.view;
    const y0 = top + 16, y1 = top + lane - 8;
    const [lo, hi] = p.y;
    const y = (val) => y1 - (val - lo) / (hi - lo) * (y1 - y0);
    ctx.fillStyle = i % 2 ? "#11151d" : "#0f1218";
    ctx.fillRect(0, top, w, lane);
    ctx.strokeStyle = "#1e2533";
    ctx.beginPath(); ctx.moveTo(0, top + lane - 0.5); ctx.lineTo(w, top + lane - 0.5); ctx.stroke();
    // Bounds and rest.
    ctx.setLineDash([3, 4]);
    ctx.strokeStyle = "#2c3547";
    ctx.beginPath();
    for (const b of [p.min, p.max, p.rest]) {
      if (b === null || b === undefined || b < lo || b > hi) continue;
      const yy = Math.round(y(b)) + 0.5;
      ctx.moveTo(PAD, yy); ctx.lineTo(w - PAD, yy);
    }
    ctx.stroke();
    ctx.setLineDash([]);
    // Per-action curves.
    ctx.save();
    ctx.beginPath(); ctx.rect(0, top + 2, w, lane - 4); ctx.clip();
    if (this.actions.length) {
      ctx.font = "600 10px ui-monospace, 'DejaVu Sans Mono', monospace";
      for (const a of this.actions) {
        if (a.parameter !== p.name) continue;
        const on = this.highlight.has(a.entry);
        ctx.strokeStyle = on ? "#f5f7ff" : c + "88";
        ctx.lineWidth = on ? 2 : 1;
        ctx.setLineDash(on ? [] : [4, 3]);
        this.path(ctx, a.points, 0, a.points.length >> 1, y);
        ctx.stroke();
        ctx.setLineDash([]);
        let peak = 0;
        for (let k = 1; k < a.points.length >> 1; k++) if (a.points[2 * k + 1] > a.points[2 * peak + 1]) peak = k;
        const px = v.x(a.points[2 * peak]), py = y(a.points[2 * peak + 1]);
        if (px > 0 && px < w) { ctx.fillStyle = on ? "#f5f7ff" : c; ctx.fillText(`${a.line}`, px + 2, Math.max(top + 12, py - 5)); }
      }
      ctx.lineWidth = 1;
    }
    // The blended track.
    const track = this.tracks[i];
    if (track && track.length) {
      const from = Math.max(0, firstAtOrAfter(track, v.t0) - 1);
      const to = Math.min(track.length >> 1, firstAtOrAfter(track, v.t1) + 1);
      ctx.strokeStyle = c; ctx.lineWidth = 1.6; ctx.lineJoin = "round";
      this.path(ctx, track, from, to, y);
      ctx.stroke();
      ctx.lineWidth = 1;
    }
    ctx.restore();
    // Labels.
    ctx.font = "600 11px ui-monospace, 'DejaVu Sans Mono', monospace";
    ctx.textBaseline = "middle";
    ctx.fillStyle = c;
    ctx.fillText(p.name, PAD, top + 9);
    const nameW = ctx.measureText(p.name).width;
    ctx.font = "10px system-ui, 'DejaVu Sans', sans-serif";
    ctx.fillStyle = "#5d6a80";
    const range = p.min !== null && p.max !== null ? "profile range" : "range of its values";
    ctx.fillText(`${value(lo)} … ${value(hi)}  (${range})`, PAD + nameW + 10, top + 9);
    if (!p.on_face) { ctx.fillStyle = "#9a7b4f"; ctx.fillText("not on the face", w - PAD - 80, top + 9); }
  }

  path(ctx, pts, from, to, y) {
    const v = this.view;
    ctx.beginPath();
    let first = true;
    for (let k = from; k < to; k++) {
      const x = v.x(pts[2 * k]), yy = y(pts[2 * k + 1]);
      if (first) { ctx.moveTo(x, yy); first = false; } else ctx.lineTo(x, yy);
    }
  }
}
