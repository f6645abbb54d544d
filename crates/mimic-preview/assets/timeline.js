// The timeline, as in the paper's Figure 2: every group and action a bar
// from its start to its end; sequences left to right in shared lanes,
// parallels stacked; each group has a header lane above its children.

import { colour, fitCanvas, nextFrame, seconds, tickStep } from "./util.js";

export const LANE = 22;
const MAX_LANE = 30;
export const RULER = 26;
export const PAD = 14;

const KIND_MARK = { fade: "∧", oscillation: "∿", keyframes: "◆", sequence: "{ }", parallel: "[ ]", macro: "def", expression: "xpr" };

/** The visible window of time, shared by the timeline and the curves. */
export class View {
  constructor() {
    this.t0 = 0; this.t1 = 1; this.duration = 1; this.width = 800;
    this.listeners = [];
  }
  onChange(f) { this.listeners.push(f); }
  changed() { for (const f of this.listeners) f(); }
  x(t) { return PAD + (t - this.t0) / (this.t1 - this.t0) * (this.width - 2 * PAD); }
  t(x) { return this.t0 + (x - PAD) / (this.width - 2 * PAD) * (this.t1 - this.t0); }
  secondsPerPixel() { return (this.t1 - this.t0) / Math.max(1, this.width - 2 * PAD); }
  set(t0, t1) {
    const d = Math.max(this.duration, 1e-6);
    const span = Math.min(Math.max(t1 - t0, Math.min(0.05, d)), d);
    let a = t0;
    a = Math.max(0, Math.min(a, d - span));
    if (a === this.t0 && a + span === this.t1) return;
    this.t0 = a; this.t1 = a + span;
    this.changed();
  }
  fit() { this.set(0, this.duration); }
  zoom(factor, at) {
    const c = at ?? (this.t0 + this.t1) / 2;
    this.set(c - (c - this.t0) * factor, c + (this.t1 - c) * factor);
  }
  pan(dt) { this.set(this.t0 + dt, this.t1 + dt); }
  isWhole() { return this.t0 <= 0 && this.t1 >= this.duration; }
}

/** Draws the timeline into `host` (a scroller with a canvas and a spacer). */
export class Timeline {
  constructor(host, view, hooks) {
    this.host = host; this.view = view; this.hooks = hooks;
    this.scheduled = nextFrame();
    this.canvas = host.querySelector("canvas");
    this.spacer = host.querySelector(".spacer");
    this.page = null; this.colours = new Map(); this.lane = LANE;
    this.highlight = new Set(); this.hover = -1;
    this.byRow = [];
    this.tip = document.createElement("div");
    this.tip.className = "tip"; this.tip.hidden = true;
    document.body.appendChild(this.tip);
    host.addEventListener("scroll", () => this.draw(), { passive: true });
    this.bindPointer();
  }

  setPage(page, colours) {
    this.page = page; this.colours = colours;
    this.byRow = [];
    page.entries.forEach((e, i) => {
      (this.byRow[e.row] ||= []).push(i);
    });
    this.layout();
  }

  layout() {
    const h = this.host.clientHeight;
    const rows = this.page ? Math.max(1, this.page.rows) : 1;
    this.lane = Math.max(LANE, Math.min(MAX_LANE, Math.floor((h - RULER - 8) / rows)));
    this.view.width = this.host.clientWidth;
    const total = RULER + (this.page ? this.page.rows : 0) * this.lane + 8;
    this.spacer.style.height = `${Math.max(0, total - h)}px`;
    this.draw();
  }

  setHighlight(set) { this.highlight = new Set(set); this.draw(); }

  /** The entry under canvas point (x, y), or -1. */
  hit(x, y) {
    if (!this.page || y < RULER) return -1;
    const row = Math.floor((y - RULER + this.host.scrollTop) / this.lane);
    const list = this.byRow[row];
    if (!list) return -1;
    const tol = 3 * this.view.secondsPerPixel();
    const t = this.view.t(x);
    let best = -1;
    for (const i of list) {
      const e = this.page.entries[i];
      if (e.start - tol <= t && t <= e.end + tol) {
        if (best < 0 || e.end - e.start < this.page.entries[best].end - this.page.entries[best].start) best = i;
      }
    }
    return best;
  }

  /** Scrolls entry `i` into view; its bar's rectangle in client pixels. */
  barRect(i) {
    const e = this.page.entries[i];
    const top = RULER + e.row * this.lane;
    const h = this.host.clientHeight;
    if (top - this.host.scrollTop < RULER || top - this.host.scrollTop + this.lane > h) {
      this.host.scrollTop = Math.max(0, top - RULER - h / 3);
    }
    if (e.end < this.view.t0 || e.start > this.view.t1) {
      const span = this.view.t1 - this.view.t0;
      this.view.set(e.start - span * 0.1, e.start + span * 0.9);
    }
    this.draw();
    const box = this.canvas.getBoundingClientRect();
    const x0 = Math.max(this.view.x(e.start), PAD), x1 = Math.min(this.view.x(e.end), this.view.width - PAD);
    return { x: box.left + x0, y: box.top + top - this.host.scrollTop + 3, w: Math.max(1, x1 - x0), h: this.lane - 6 };
  }

  bindPointer() {
    const c = this.canvas;
    let drag = null;
    const local = (ev) => {
      const b = c.getBoundingClientRect();
      return [ev.clientX - b.left, ev.clientY - b.top];
    };
    c.addEventListener("pointerdown", (ev) => {
      const [x, y] = local(ev);
      c.setPointerCapture(ev.pointerId);
      drag = { x, y, t0: this.view.t0, moved: false, ruler: y < RULER };
      if (drag.ruler) this.hooks.seek(this.view.t(x));
    });
    c.addEventListener("pointermove", (ev) => {
      const [x, y] = local(ev);
      if (drag) {
        if (Math.abs(x - drag.x) > 3) drag.moved = true;
        if (drag.ruler) { this.hooks.seek(this.view.t(x)); return; }
        if (drag.moved) {
          this.host.classList.add("panning");
          const dt = (drag.x - x) * this.view.secondsPerPixel();
          this.view.set(drag.t0 + dt, drag.t0 + dt + (this.view.t1 - this.view.t0));
        }
        return;
      }
      const i = this.hit(x, y);
      if (i !== this.hover) { this.hover = i; this.draw(); }
      this.showTip(i, ev);
    });
    const end = (ev) => {
      if (!drag) return;
      const [x, y] = local(ev);
      this.host.classList.remove("panning");
      if (!drag.moved && !drag.ruler) {
        const i = this.hit(x, y);
        if (i >= 0) this.hooks.select(i);
      }
      drag = null;
    };
    c.addEventListener("pointerup", end);
    c.addEventListener("pointercancel", () => { drag = null; this.host.classList.remove("panning"); });
    c.addEventListener("pointerleave", () => { this.tip.hidden = true; if (this.hover >= 0) { this.hover = -1; this.draw(); } });
    c.addEventListener("wheel", (ev) => {
      if (ev.ctrlKey || ev.metaKey || ev.altKey) {
        ev.preventDefault();
        this.view.zoom(Math.exp(ev.deltaY * 0.002), this.view.t(local(ev)[0]));
      } else if (ev.shiftKey || Math.abs(ev.deltaX) > Math.abs(ev.deltaY)) {
        ev.preventDefault();
        this.view.pan((ev.deltaX || ev.deltaY) * this.view.secondsPerPixel());
      }
    }, { passive: false });
  }

  showTip(i, ev) {
    if (i < 0) { this.tip.hidden = true; return; }
    const e = this.page.entries[i];
    const lines = e.lines[0] === e.lines[1] ? `line ${e.lines[0]}` : `lines ${e.lines[0]}–${e.lines[1]}`;
    const what = e.parameter ? `${e.kind} <b>${e.parameter}</b>` : e.uses ? `${e.kind} <b>${e.uses}</b>` : e.kind;
    this.tip.innerHTML = `${what} <span class="k">· ${lines}</span><br>` +
      `${seconds(e.start)} s → ${seconds(e.end)} s <span class="k">(${seconds(e.end - e.start)} s)</span>` +
      (e.definition ? `<br><span class="k">in def</span> <b>${e.definition}</b>` : "");
    this.tip.hidden = false;
    this.tip.style.left = `${ev.clientX + 14}px`;
    this.tip.style.top = `${ev.clientY + 12}px`;
  }

  /** Draws in the next frame; many calls in one frame draw once. */
  draw() {
    this.scheduled(() => this.drawNow());
  }

  drawNow() {
    const w = this.host.clientWidth, h = this.host.clientHeight;
    this.view.width = w;
    const ctx = fitCanvas(this.canvas, w, h);
    ctx.fillStyle = "#0f1218";
    ctx.fillRect(0, 0, w, h);
    if (!this.page) return;
    const v = this.view, scroll = this.host.scrollTop;
    const step = tickStep(v.secondsPerPixel());
    // Grid.
    ctx.strokeStyle = "#1b2130"; ctx.lineWidth = 1;
    ctx.beginPath();
    for (let t = Math.ceil(v.t0 / step) * step; t <= v.t1; t += step) {
      const x = Math.round(v.x(t)) + 0.5;
      ctx.moveTo(x, RULER); ctx.lineTo(x, h);
    }
    ctx.stroke();
    const firstRow = Math.floor(scroll / this.lane) - 1, lastRow = Math.ceil((scroll + h) / this.lane) + 1;
    const entries = this.page.entries;
    ctx.save();
    ctx.beginPath(); ctx.rect(0, RULER, w, h - RULER); ctx.clip();
    ctx.font = "11px system-ui, 'DejaVu Sans', sans-serif";
    ctx.textBaseline = "middle";
    const hl = this.highlight, dim = hl.size > 0;
    // Groups first (their area), then bars.
    for (let i = 0; i < entries.length; i++) {
      const e = entries[i];
      if (e.end < v.t0 || e.start > v.t1) continue;
      if (e.row + e.rows < firstRow || e.row > lastRow) continue;
      if (e.action !== undefined) continue;
      const x0 = v.x(e.start), x1 = v.x(e.end);
      const y = RULER + e.row * this.lane - scroll;
      const group = e.kind === "sequence" || e.kind === "parallel";
      const tint = group ? "255,255,255" : e.kind === "macro" ? "199,146,234" : "79,214,224";
      ctx.fillStyle = `rgba(${tint},0.028)`;
      ctx.fillRect(x0, y + 1, Math.max(1, x1 - x0), e.rows * this.lane - 2);
      ctx.strokeStyle = `rgba(${tint},${hl.has(i) ? 0.0 : 0.10})`;
      ctx.strokeRect(Math.round(x0) + 0.5, y + 1.5, Math.max(1, Math.round(x1 - x0) - 1), e.rows * this.lane - 3);
    }
    // Action bars are batched into one path per colour (and dimmed or
    // not), so that ten thousand bars cost a few fills, not ten thousand.
    const batches = new Map();
    const batch = (key) => {
      let b = batches.get(key);
      if (!b) { b = { body: new Path2D(), edge: new Path2D() }; batches.set(key, b); }
      return b;
    };
    const labels = [], outlines = [], groups = [];
    for (let row = Math.max(0, firstRow); row <= lastRow; row++) {
      const list = this.byRow[row];
      if (!list) continue;
      const y = RULER + row * this.lane - scroll;
      for (const i of list) {
        const e = entries[i];
        if (e.end < v.t0 || e.start > v.t1) continue;
        const x0 = v.x(e.start), x1 = v.x(e.end);
        const bw = Math.max(2, x1 - x0);
        const on = hl.has(i), hover = i === this.hover;
        if (on) outlines.push([x0, y, bw]);
        if (e.action === undefined) { groups.push([i, x0, x1, bw, y, on || hover]); continue; }
        const c = this.colours.get(e.parameter) || "#7aa2ff";
        const b = batch(`${c}|${on || hover ? 1 : 0}|${dim && !on ? 1 : 0}`);
        if (bw >= 8) {
          roundRectPath(b.body, x0, y + 3, bw, this.lane - 6, 4);
          b.edge.rect(x0, y + 3, Math.min(3, bw), this.lane - 6);
        } else {
          b.body.rect(x0, y + 3, bw, this.lane - 6);
        }
        if (x1 - x0 > 20) labels.push([e, x0, x1, y, dim && !on]);
      }
    }
    for (const [key, b] of batches) {
      const [c, strong, faded] = key.split("|");
      ctx.globalAlpha = faded === "1" ? 0.45 : 1;
      ctx.fillStyle = c + (strong === "1" ? "66" : "3a");
      ctx.fill(b.body);
      ctx.fillStyle = c;
      ctx.fill(b.edge);
    }
    for (const [e, x0, x1, y, faded] of labels) {
      ctx.globalAlpha = faded ? 0.45 : 1;
      this.label(ctx, `${e.lines[0]}`, `${e.parameter} ${KIND_MARK[e.kind]}`, x0 + 7, x1, y + this.lane / 2, "#e6ecf7");
    }
    for (const [i, x0, x1, bw, y, strong] of groups) {
      const e = entries[i];
      ctx.globalAlpha = dim && !hl.has(i) ? 0.45 : 1;
      const tint = e.kind === "macro" ? "#c792ea" : e.kind === "expression" ? "#4fd6e0" : "#8491a7";
      ctx.fillStyle = strong ? tint : tint + "99";
      const my = y + this.lane / 2 + 5;
      ctx.fillRect(x0, my, bw, 2);
      ctx.fillRect(x0, my - 5, 2, 7);
      ctx.fillRect(x0 + bw - 2, my - 5, 2, 7);
      const name = e.uses ? `${KIND_MARK[e.kind]} ${e.uses}` : `${KIND_MARK[e.kind]} ${e.kind}`;
      const lines = e.lines[0] === e.lines[1] ? `${e.lines[0]}` : `${e.lines[0]}–${e.lines[1]}`;
      this.label(ctx, lines, name, x0 + 6, x1, y + this.lane / 2 - 2, "#aab6ca");
    }
    ctx.globalAlpha = 1;
    ctx.strokeStyle = "#f5f7ff"; ctx.lineWidth = 2;
    for (const [x0, y, bw] of outlines) {
      roundRect(ctx, x0 - 1, y + 2, bw + 2, this.lane - 4, 5); ctx.stroke();
    }
    ctx.lineWidth = 1;
    ctx.restore();
    this.drawRuler(ctx, w, step);
  }

  label(ctx, line, text, x, x1, y, colour) {
    const room = Math.min(x1, this.view.width) - Math.max(x, 0) - 6;
    if (room < 14) return;
    const start = Math.max(x, 4);
    ctx.save();
    ctx.beginPath(); ctx.rect(start, y - 9, room, 18); ctx.clip();
    ctx.fillStyle = "#ffb454";
    ctx.font = "600 10px ui-monospace, 'DejaVu Sans Mono', monospace";
    ctx.fillText(line, start, y);
    const lw = ctx.measureText(line).width + 5;
    ctx.fillStyle = colour;
    ctx.font = "11px system-ui, 'DejaVu Sans', sans-serif";
    ctx.fillText(text, start + lw, y);
    ctx.restore();
  }

  drawRuler(ctx, w, step) {
    const v = this.view;
    ctx.fillStyle = "#131823";
    ctx.fillRect(0, 0, w, RULER);
    ctx.strokeStyle = "#262e3d";
    ctx.beginPath(); ctx.moveTo(0, RULER - 0.5); ctx.lineTo(w, RULER - 0.5); ctx.stroke();
    ctx.fillStyle = "#8491a7"; ctx.strokeStyle = "#4a566b";
    ctx.font = "10px ui-monospace, 'DejaVu Sans Mono', monospace";
    ctx.textBaseline = "middle";
    ctx.beginPath();
    for (let t = Math.ceil(v.t0 / step) * step; t <= v.t1 + 1e-9; t += step) {
      const x = Math.round(v.x(t)) + 0.5;
      ctx.moveTo(x, RULER - 7); ctx.lineTo(x, RULER - 1);
      ctx.fillText(`${seconds(t, 3)} s`, x + 3, 10);
    }
    ctx.stroke();
    // The program's end.
    const xe = v.x(v.duration);
    if (xe <= w) {
      ctx.fillStyle = "#ffb454";
      ctx.fillRect(Math.round(xe) - 1, 0, 2, RULER);
    }
  }
}

function roundRect(ctx, x, y, w, h, r) {
  ctx.beginPath();
  roundRectPath(ctx, x, y, w, h, r);
}

/** Adds a rounded rectangle to a path (a context or a Path2D). */
function roundRectPath(path, x, y, w, h, r) {
  const rr = Math.min(r, w / 2, h / 2);
  path.moveTo(x + rr, y);
  path.arcTo(x + w, y, x + w, y + h, rr);
  path.arcTo(x + w, y + h, x, y + h, rr);
  path.arcTo(x, y + h, x, y, rr);
  path.arcTo(x, y, x + w, y, rr);
  path.closePath();
}
