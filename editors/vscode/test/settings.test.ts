import assert from "node:assert/strict";
import { test } from "node:test";
import { answerConfiguration, DEFAULTS, needsRestart, readSettings, toServerSettings } from "../src/settings";

const getter = (values: Record<string, unknown>) => (key: string) => values[key];

test("defaults when nothing is set: only inlayHints is sent", () => {
  assert.deepEqual(readSettings(getter({})), DEFAULTS);
  // No rate, tolerance or profile: the project's mimic.toml must apply.
  assert.deepEqual(toServerSettings(DEFAULTS), { mimic: { inlayHints: { enable: true } } });
  // null is what VS Code answers for a setting whose default is null.
  const nulls = readSettings(getter({
    profile: "", rate: null, tolerance: null, maxSamples: null, defines: {}, "server.path": "",
    root: "", allowRead: [], maxFileBytes: null, docsUrl: "",
  }));
  assert.deepEqual(toServerSettings(nulls), { mimic: { inlayHints: { enable: true } } });
});

test("settings map to the server's `mimic` section", () => {
  const s = readSettings(getter({
    profile: " arkit ",
    rate: 30,
    tolerance: 0.001,
    maxSamples: 5000,
    defines: { blink: 0.15, smile: 1 },
    root: " .. ",
    allowRead: ["/srv/faces", " ../shared "],
    maxFileBytes: 1048576,
    docsUrl: "https://example.org/mimic/{code}.html",
    "inlayHints.enable": false,
    "server.path": "/opt/mimic-ls",
    "trace.server": "verbose",
  }));
  assert.equal(s.serverPath, "/opt/mimic-ls");
  assert.equal(s.traceServer, "verbose");
  // server.path and trace.server are the client's business, not sent.
  assert.deepEqual(toServerSettings(s), {
    mimic: {
      profile: "arkit",
      rate: 30,
      tolerance: 0.001,
      maxSamples: 5000,
      defines: { blink: 0.15, smile: 1 },
      root: "..",
      allowRead: ["/srv/faces", "../shared"],
      maxFileBytes: 1048576,
      docsUrl: "https://example.org/mimic/{code}.html",
      inlayHints: { enable: false },
    },
  });
});

test("the read policy and the docs URL are sent one by one, only when set", () => {
  const sent = (values: Record<string, unknown>) => toServerSettings(readSettings(getter(values))).mimic;
  assert.deepEqual(sent({ root: "faces" }), { root: "faces", inlayHints: { enable: true } });
  assert.deepEqual(sent({ allowRead: ["/srv/faces"] }), { allowRead: ["/srv/faces"], inlayHints: { enable: true } });
  assert.deepEqual(sent({ maxFileBytes: 1 }), { maxFileBytes: 1, inlayHints: { enable: true } });
  assert.deepEqual(sent({ docsUrl: "https://example.org/codes/" }), { docsUrl: "https://example.org/codes/", inlayHints: { enable: true } });
  // Unset, empty or blank: the key is absent, not sent empty.
  for (const values of [{}, { root: "  " }, { allowRead: [] }, { allowRead: [" ", ""] }, { maxFileBytes: null }, { docsUrl: " " }]) {
    const mimic = sent(values);
    for (const key of ["root", "allowRead", "maxFileBytes", "docsUrl"]) {
      assert.equal(key in mimic, false, `${key} sent for ${JSON.stringify(values)}`);
    }
  }
  // Pulled by workspace/configuration: the same values, null when not set.
  const s = readSettings(getter({ allowRead: ["/srv/faces"], docsUrl: "https://example.org/codes/" }));
  assert.deepEqual(
    answerConfiguration([{ section: "mimic.allowRead" }, { section: "mimic.docsUrl" }, { section: "mimic.root" }, { section: "mimic.maxFileBytes" }], s),
    [["/srv/faces"], "https://example.org/codes/", null, null],
  );
});

test("a profile path is sent as written", () => {
  const s = readSettings(getter({ profile: "profiles/face.toml" }));
  assert.deepEqual(toServerSettings(s).mimic.profile, "profiles/face.toml");
});

test("wrong types and values out of range count as not set", () => {
  const s = readSettings(getter({
    profile: 3,
    rate: -1,
    tolerance: -0.5,
    maxSamples: 1.5,
    defines: ["x"],
    root: 3,
    allowRead: "/srv/faces",
    maxFileBytes: 0,
    docsUrl: false,
    "inlayHints.enable": "yes",
    "server.path": "  ",
    "trace.server": "loud",
  }));
  assert.deepEqual(s, DEFAULTS);
  assert.equal(readSettings(getter({ rate: 0 })).rate, undefined);
  assert.equal(readSettings(getter({ rate: Number.NaN })).rate, undefined);
  assert.equal(readSettings(getter({ rate: "60" })).rate, undefined);
  assert.equal(readSettings(getter({ rate: 23.976 })).rate, 23.976);
  assert.equal(readSettings(getter({ tolerance: 0 })).tolerance, 0);
  assert.equal(readSettings(getter({ maxSamples: 0 })).maxSamples, 0);
  assert.deepEqual(readSettings(getter({ defines: { a: 1, b: "2", c: null } })).defines, { a: 1 });
  assert.equal(readSettings(getter({ maxFileBytes: 1.5 })).maxFileBytes, undefined);
  assert.equal(readSettings(getter({ maxFileBytes: -1 })).maxFileBytes, undefined);
  assert.equal(readSettings(getter({ maxFileBytes: "1024" })).maxFileBytes, undefined);
  assert.deepEqual(readSettings(getter({ allowRead: ["/a", 3, null, "b"] })).allowRead, ["/a", "b"]);
});

test("workspace/configuration answers", () => {
  const s = { ...DEFAULTS, rate: 25 };
  assert.deepEqual(
    answerConfiguration([{ section: "mimic" }, { section: "mimic.rate" }, { section: "mimic.tolerance" }, { section: "mimic.inlayHints.enable" }, { section: "other" }, {}], s),
    [{ rate: 25, inlayHints: { enable: true } }, 25, null, true, null, { mimic: { rate: 25, inlayHints: { enable: true } } }],
  );
});

test("only a new server path restarts the server", () => {
  assert.equal(needsRestart(DEFAULTS, { ...DEFAULTS, rate: 10 }), false);
  assert.equal(needsRestart(DEFAULTS, { ...DEFAULTS, defines: { a: 1 } }), false);
  assert.equal(needsRestart(DEFAULTS, { ...DEFAULTS, allowRead: ["/srv"], root: "..", maxFileBytes: 10, docsUrl: "x" }), false);
  assert.equal(needsRestart(DEFAULTS, { ...DEFAULTS, serverPath: "/x/mimic-ls" }), true);
});
