// The faber extension's client: starts `faber lsp` (the language server,
// over stdio) for `.fab` files and restarts it when its settings change.
'use strict';

const vscode = require('vscode');
const { LanguageClient, TransportKind } = require('vscode-languageclient/node');

/** @type {LanguageClient | undefined} */
let client;

/** The server's command line, from the `faber.server.*` settings. */
function serverOptions() {
  const config = vscode.workspace.getConfiguration('faber');
  const command = config.get('server.path') || 'faber';
  const args = ['lsp', ...(config.get('server.extraArgs') || [])];
  const run = { command, args, transport: TransportKind.stdio };
  return { run, debug: run };
}

async function start(context) {
  const clientOptions = {
    documentSelector: [
      { scheme: 'file', language: 'faber' },
      { scheme: 'untitled', language: 'faber' },
      // The stdlib's modules, which the server serves as read-only documents.
      { pattern: '**/*.fab' },
    ],
    outputChannelName: 'faber',
  };
  client = new LanguageClient('faber', 'faber language server', serverOptions(), clientOptions);
  try {
    await client.start();
  } catch (err) {
    const path = vscode.workspace.getConfiguration('faber').get('server.path') || 'faber';
    vscode.window.showErrorMessage(
      `faber: could not start the language server with \`${path} lsp\` (${err && err.message ? err.message : err}). ` +
        'Install faber (cargo install --path cli) or set "faber.server.path".'
    );
    client = undefined;
  }
}

async function stop() {
  if (client) {
    const c = client;
    client = undefined;
    await c.stop();
  }
}

/** Called by VS Code when a faber file is first opened. */
async function activate(context) {
  context.subscriptions.push(
    vscode.commands.registerCommand('faber.restartServer', async () => {
      await stop();
      await start(context);
    }),
    vscode.workspace.onDidChangeConfiguration(async (e) => {
      if (e.affectsConfiguration('faber.server')) {
        await stop();
        await start(context);
      }
    })
  );
  await start(context);
}

/** Called by VS Code on shutdown. */
function deactivate() {
  return stop();
}

module.exports = { activate, deactivate };
