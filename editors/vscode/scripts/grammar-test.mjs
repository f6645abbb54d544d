// Runs vscode-tmgrammar-test on syntax/tests/tmgrammar/* against the grammars
// as the extension ships them (package.json `contributes.grammars`), after
// copying them in. Exits non-zero on any failed assertion or if no fixture exists.
import { execFileSync } from "node:child_process";
import { readdirSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const root = join(dirname(fileURLToPath(import.meta.url)), "..");
execFileSync(process.execPath, [join(root, "scripts", "copy-grammars.mjs")], { stdio: "inherit" });
const dir = join(root, "..", "..", "syntax", "tests", "tmgrammar");
const fixtures = readdirSync(dir).filter((f) => /\.(mimic|xpr)$/.test(f));
if (fixtures.length === 0) {
  console.error(`no grammar fixtures in ${dir}`);
  process.exit(1);
}
const bin = join(root, "node_modules", "vscode-tmgrammar-test", "dist", "unit.js");
execFileSync(process.execPath, [bin, "--config", join(root, "package.json"), ...fixtures.map((f) => join(dir, f))], {
  stdio: "inherit",
  cwd: root,
});
console.log(`grammar tests: ${fixtures.length} fixture files passed`);
execFileSync(process.execPath, [join(root, "scripts", "grammar-sweep.mjs")], { stdio: "inherit" });
