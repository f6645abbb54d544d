import assert from "node:assert/strict";
import { test } from "node:test";
import { Environment, INSTALL_COMMAND, resolveServerPath } from "../src/serverPath";

function env(files: string[], over: Partial<Environment> = {}): Environment {
  const set = new Set(files);
  return {
    platform: "linux",
    env: { PATH: "/usr/local/bin:/usr/bin" },
    home: "/home/u",
    workspaceFolders: ["/work/proj"],
    isExecutable: (p) => set.has(p),
    ...over,
  };
}

test("a bare name is looked up on PATH, in order", () => {
  assert.deepEqual(resolveServerPath("mimic-ls", env(["/usr/bin/mimic-ls", "/usr/local/bin/mimic-ls"])), { ok: true, path: "/usr/local/bin/mimic-ls" });
  assert.deepEqual(resolveServerPath("", env(["/usr/bin/mimic-ls"])), { ok: true, path: "/usr/bin/mimic-ls" });
});

test("~/.cargo/bin is tried after PATH", () => {
  assert.deepEqual(resolveServerPath("mimic-ls", env(["/home/u/.cargo/bin/mimic-ls"])), { ok: true, path: "/home/u/.cargo/bin/mimic-ls" });
});

test("absolute, home-relative and workspace-relative paths", () => {
  assert.deepEqual(resolveServerPath("/opt/m/mimic-ls", env(["/opt/m/mimic-ls"])), { ok: true, path: "/opt/m/mimic-ls" });
  assert.deepEqual(resolveServerPath("~/bin/mimic-ls", env(["/home/u/bin/mimic-ls"])), { ok: true, path: "/home/u/bin/mimic-ls" });
  assert.deepEqual(resolveServerPath("target/release/mimic-ls", env(["/work/proj/target/release/mimic-ls"])), {
    ok: true,
    path: "/work/proj/target/release/mimic-ls",
  });
  // An absolute path is not searched on PATH.
  assert.equal(resolveServerPath("/nope/mimic-ls", env(["/usr/bin/mimic-ls"])).ok, false);
});

test("Windows: PATHEXT and ; separated PATH", () => {
  const e = env(["C:\\tools\\mimic-ls.EXE"], { platform: "win32", env: { Path: "C:\\tools;C:\\other", PATHEXT: ".COM;.EXE" }, home: "C:\\Users\\u" });
  assert.deepEqual(resolveServerPath("mimic-ls", e), { ok: true, path: "C:\\tools\\mimic-ls.EXE" });
});

test("a missing server gives the install command", () => {
  const r = resolveServerPath("mimic-ls", env([]));
  assert.equal(r.ok, false);
  if (!r.ok) {
    assert.match(r.message, /not found/);
    assert.ok(r.message.includes(INSTALL_COMMAND), r.message);
    assert.ok(r.message.includes("mimic.server.path"), r.message);
  }
  assert.equal(INSTALL_COMMAND, "cargo install --path crates/mimic-ls");
});
