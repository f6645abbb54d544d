// Checks package.json against what the extension code and the docs promise.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { test } from "node:test";

const root = join(__dirname, "..", "..");
const pkg = JSON.parse(readFileSync(join(root, "package.json"), "utf8"));

test("languages and grammars", () => {
  const langs = Object.fromEntries(pkg.contributes.languages.map((l: { id: string }) => [l.id, l]));
  assert.deepEqual(langs.mimic.extensions, [".mimic"]);
  assert.deepEqual(langs["mimic-xpr"].extensions, [".xpr"]);
  const grammars = pkg.contributes.grammars.map((g: { scopeName: string; path: string }) => [g.scopeName, g.path]);
  assert.deepEqual(grammars, [
    ["source.mimic", "./syntaxes/mimic.tmLanguage.json"],
    ["source.mimic-xpr", "./syntaxes/mimic-xpr.tmLanguage.json"],
  ]);
});

test("settings and defaults", () => {
  const p = pkg.contributes.configuration.properties;
  assert.equal(p["mimic.profile"].default, "");
  // Unset overrides: the project's mimic.toml applies (the client sends nothing).
  for (const key of ["mimic.rate", "mimic.tolerance", "mimic.maxSamples"]) {
    assert.equal(p[key].default, null, key);
    assert.ok(p[key].type.includes("null"), key);
  }
  assert.deepEqual(p["mimic.defines"].default, {});
  assert.deepEqual(p["mimic.defines"].additionalProperties, { type: "number" });
  assert.match(p["mimic.profile"].markdownDescription, /path of a profile file/);
  assert.match(p["mimic.profile"].markdownDescription, /ends in `\.toml`/);
  assert.equal(p["mimic.inlayHints.enable"].default, true);
  // The read policy and the docs URL: unset by default, so nothing is sent.
  assert.equal(p["mimic.root"].default, "");
  assert.deepEqual(p["mimic.allowRead"].default, []);
  assert.deepEqual(p["mimic.allowRead"].items, { type: "string" });
  assert.equal(p["mimic.maxFileBytes"].default, null);
  assert.deepEqual(p["mimic.maxFileBytes"].type, ["integer", "null"]);
  assert.equal(p["mimic.docsUrl"].default, "");
  for (const key of ["mimic.root", "mimic.allowRead", "mimic.maxFileBytes", "mimic.docsUrl"]) {
    assert.ok(p[key].markdownDescription.length > 60, `${key} has a description`);
  }
  assert.match(p["mimic.root"].markdownDescription, /relative to the workspace folder/);
  assert.match(p["mimic.allowRead"].markdownDescription, /--allow-read/);
  assert.match(p["mimic.maxFileBytes"].markdownDescription, /--max-file-bytes/);
  assert.match(p["mimic.docsUrl"].markdownDescription, /\{code\}/);
  // Empty: the server bundled in the platform package.
  assert.equal(p["mimic.server.path"].default, "");
  assert.deepEqual(p["mimic.trace.server"].enum, ["off", "messages", "verbose"]);
});

test("commands", () => {
  const titles = pkg.contributes.commands.map((c: { category: string; title: string; command: string }) => `${c.command}=${c.category}: ${c.title}`);
  for (const t of [
    "mimic.compileJson=MIMIC: Compile to JSON",
    "mimic.compileCsv=MIMIC: Compile to CSV",
    "mimic.compileLiveLink=MIMIC: Compile to Live Link Face CSV",
    "mimic.compileGltf=MIMIC: Compile to glTF",
    "mimic.showCurves=MIMIC: Show curves",
    "mimic.showTimeline=MIMIC: Show timeline",
    "mimic.openPreview=MIMIC: Open Preview",
  ]) {
    assert.ok(titles.includes(t), `${t} in ${titles}`);
  }
});

test("language configuration and snippets", () => {
  const conf = JSON.parse(readFileSync(join(root, "language-configuration.json"), "utf8"));
  assert.equal(conf.comments.lineComment, "//");
  assert.deepEqual(conf.comments.blockComment, ["/*", "*/"]);
  assert.ok(conf.indentationRules.increaseIndentPattern);
  const snippets = JSON.parse(readFileSync(join(root, "snippets", "mimic.json"), "utf8"));
  const prefixes = Object.values(snippets).map((s) => (s as { prefix: string }).prefix);
  for (const p of ["main", "def", "defxpr", "fade", "osc", "keyframes"]) assert.ok(prefixes.includes(p), `snippet ${p}`);
});
