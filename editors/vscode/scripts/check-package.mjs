// After `vsce package`: the .vsix exists and holds what the manifest refers to.
import { execFileSync } from "node:child_process";
import { readFileSync, statSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const root = join(dirname(fileURLToPath(import.meta.url)), "..");
const vsix = join(root, "mimic.vsix");
const head = readFileSync(vsix).subarray(0, 2).toString("latin1");
if (head !== "PK" || statSync(vsix).size < 10_000) throw new Error(`${vsix} is not a plausible .vsix`);
const listed = execFileSync(process.execPath, [join(root, "node_modules", "@vscode", "vsce", "vsce"), "ls", "--no-dependencies"], {
  cwd: root,
  encoding: "utf8",
}).split(/\r?\n/).map((s) => s.trim()).filter(Boolean);
const required = [
  "package.json",
  "dist/extension.js",
  "language-configuration.json",
  "xpr-language-configuration.json",
  "syntaxes/mimic.tmLanguage.json",
  "syntaxes/mimic-xpr.tmLanguage.json",
  "snippets/mimic.json",
  "LICENSE",
  "README.md",
];
const missing = required.filter((f) => !listed.includes(f));
if (missing.length) throw new Error(`missing from the package: ${missing.join(", ")}\npackaged: ${listed.join(", ")}`);
const leaked = listed.filter((f) => f.startsWith("src/") || f.startsWith("node_modules/") || f.endsWith(".map"));
if (leaked.length) throw new Error(`should not be packaged: ${leaked.join(", ")}`);
console.log(`package ok: mimic.vsix, ${listed.length} files`);
