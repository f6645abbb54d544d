import assert from "node:assert/strict";
import { test } from "node:test";
import { answerConfiguration, DEFAULTS, needsRestart, readSettings, toServerSettings } from "../src/settings";

const getter = (values: Record<string, unknown>) => (key: string) => values[key];

test("defaults when nothing is set", () => {
  assert.deepEqual(readSettings(getter({})), DEFAULTS);
  assert.deepEqual(toServerSettings(DEFAULTS), { mimic: { profile: "", rate: 60, inlayHints: { enable: true } } });
});

test("settings map to the server's `mimic` section", () => {
  const s = readSettings(getter({
    profile: " arkit ",
    rate: 30,
    "inlayHints.enable": false,
    "server.path": "/opt/mimic-ls",
    "trace.server": "verbose",
  }));
  assert.equal(s.serverPath, "/opt/mimic-ls");
  assert.equal(s.traceServer, "verbose");
  // server.path and trace.server are the client's business, not sent.
  assert.deepEqual(toServerSettings(s), { mimic: { profile: "arkit", rate: 30, inlayHints: { enable: false } } });
});

test("wrong types and bad rates fall back to the defaults", () => {
  const s = readSettings(getter({ profile: 3, rate: -1, "inlayHints.enable": "yes", "server.path": "  ", "trace.server": "loud" }));
  assert.deepEqual(s, DEFAULTS);
  assert.equal(readSettings(getter({ rate: 0 })).rate, 60);
  assert.equal(readSettings(getter({ rate: Number.NaN })).rate, 60);
  assert.equal(readSettings(getter({ rate: 23.976 })).rate, 23.976);
});

test("workspace/configuration answers", () => {
  const s = { ...DEFAULTS, rate: 25 };
  assert.deepEqual(answerConfiguration([{ section: "mimic" }, { section: "mimic.rate" }, { section: "mimic.inlayHints.enable" }, { section: "other" }, {}], s), [
    { profile: "", rate: 25, inlayHints: { enable: true } },
    25,
    true,
    null,
    { mimic: { profile: "", rate: 25, inlayHints: { enable: true } } },
  ]);
});

test("only a new server path restarts the server", () => {
  assert.equal(needsRestart(DEFAULTS, { ...DEFAULTS, rate: 10 }), false);
  assert.equal(needsRestart(DEFAULTS, { ...DEFAULTS, serverPath: "/x/mimic-ls" }), true);
});
