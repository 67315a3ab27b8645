// The RDR extension: .rdr files get the TextMate grammar (syntaxes/, generated from rdrkit's
// grammar) and the language server `rdrkit lsp` (diagnostics, lint findings, formatting,
// completion, hovers), started over stdio with the command the `rdrkit.path` setting names.
"use strict";

const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function serverOptions() {
  const config = vscode.workspace.getConfiguration("rdrkit");
  return {
    command: config.get("path", "rdrkit"),
    args: config.get("args", ["lsp"]),
    transport: TransportKind.stdio,
  };
}

async function start(context) {
  client = new LanguageClient("rdrkit", "RDR", serverOptions(), {
    documentSelector: [
      { scheme: "file", language: "rdr" },
      { scheme: "untitled", language: "rdr" },
    ],
    synchronize: { configurationSection: "rdrkit" },
  });
  try {
    await client.start();
  } catch (err) {
    const path = vscode.workspace.getConfiguration("rdrkit").get("path", "rdrkit");
    vscode.window.showErrorMessage(
      `RDR: could not start the language server with "${path} lsp" (${err.message}). ` +
        'Install it with pip install "rdrkit[lsp]", or set rdrkit.path to its full path.'
    );
  }
  context.subscriptions.push({ dispose: () => client && client.stop() });
}

async function activate(context) {
  context.subscriptions.push(
    vscode.commands.registerCommand("rdrkit.restartServer", async () => {
      if (client) {
        await client.stop();
      }
      await start(context);
    }),
    vscode.workspace.onDidChangeConfiguration(async (event) => {
      if (event.affectsConfiguration("rdrkit.path") || event.affectsConfiguration("rdrkit.args")) {
        await vscode.commands.executeCommand("rdrkit.restartServer");
      }
    })
  );
  await start(context);
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
