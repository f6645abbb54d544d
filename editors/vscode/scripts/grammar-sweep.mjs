// Tokenizes every example and conformance program (all valid MIMIC) with the
// shipped TextMate grammars and fails if any token is scoped `invalid.*`:
// the grammar must not flag valid input. Complements the assertion fixtures.
import { readFileSync, readdirSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const vt = require("vscode-textmate");
const onig = require("vscode-oniguruma");

const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..", "..");
const wasm = readFileSync(require.resolve("vscode-oniguruma/release/onig.wasm")).buffer;
const onigLib = onig.loadWASM(wasm).then(() => ({
  createOnigScanner: (patterns) => new onig.OnigScanner(patterns),
  createOnigString: (s) => new onig.OnigString(s),
}));
const files = { "source.mimic": "mimic", "source.mimic-xpr": "mimic-xpr" };
const registry = new vt.Registry({
  onigLib,
  loadGrammar: async (scope) => {
    const path = join(root, "syntax", `${files[scope]}.tmLanguage.json`);
    return vt.parseRawGrammar(readFileSync(path, "utf8"), path);
  },
});

const dirs = [join(root, "examples"), join(root, "tests", "conformance", "cases")];
let checked = 0;
const failures = [];
for (const dir of dirs) {
  for (const name of readdirSync(dir).sort()) {
    const scope = name.endsWith(".mimic") ? "source.mimic" : name.endsWith(".xpr") ? "source.mimic-xpr" : null;
    if (!scope) continue;
    const grammar = await registry.loadGrammar(scope);
    let state = vt.INITIAL;
    const lines = readFileSync(join(dir, name), "utf8").replace(/^\uFEFF/, "").split(/\r?\n/);
    lines.forEach((line, i) => {
      const r = grammar.tokenizeLine(line, state);
      state = r.ruleStack;
      for (const t of r.tokens) {
        if (t.scopes.some((s) => s.startsWith("invalid"))) {
          failures.push(`${name}:${i + 1}:${t.startIndex + 1}: ${JSON.stringify(line.slice(t.startIndex, t.endIndex))} is ${t.scopes.join(" ")}`);
        }
      }
    });
    checked++;
  }
}
if (checked === 0) {
  console.error("grammar sweep: no example or conformance files found");
  process.exit(1);
}
if (failures.length) {
  console.error(failures.join("\n"));
  console.error(`grammar sweep: ${failures.length} invalid tokens in valid programs`);
  process.exit(1);
}
console.log(`grammar sweep: ${checked} valid files tokenized, no invalid scopes`);
