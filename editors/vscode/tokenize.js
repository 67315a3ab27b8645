// Tokenises .rdr files with the extension's TextMate grammar in VS Code's own engine
// (vscode-textmate and vscode-oniguruma), for rdrkit's test that the grammar agrees with the
// parser (tests/highlight/test_agreement.py). Usage: node tokenize.js GRAMMAR FILE...
// Prints JSON: one list per file, one list per line, one [start, end, scopes] per token.
"use strict";

const fs = require("fs");
const path = require("path");
const textmate = require("vscode-textmate");
const oniguruma = require("vscode-oniguruma");

async function main() {
  const [grammarPath, ...files] = process.argv.slice(2);
  const wasm = fs.readFileSync(path.join(path.dirname(require.resolve("vscode-oniguruma")), "onig.wasm"));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const registry = new textmate.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (s) => new oniguruma.OnigString(s),
    }),
    loadGrammar: async () =>
      textmate.parseRawGrammar(fs.readFileSync(grammarPath, "utf-8"), grammarPath),
  });
  const grammar = await registry.loadGrammar("source.rdr");
  const out = files.map((file) => {
    let state = textmate.INITIAL;
    return fs
      .readFileSync(file, "utf-8")
      .split("\n")
      .map((line) => {
        const result = grammar.tokenizeLine(line, state);
        state = result.ruleStack;
        return result.tokens.map((t) => [t.startIndex, t.endIndex, t.scopes]);
      });
  });
  process.stdout.write(JSON.stringify(out));
}

main().catch((err) => {
  process.stderr.write(`${err.stack}\n`);
  process.exit(1);
});
