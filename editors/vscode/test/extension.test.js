// Tests the client (extension.js) without VS Code: `vscode` and
// `vscode-languageclient/node` are replaced by recorders, and the test
// checks that activation starts `<faber.server.path> lsp` over stdio for the
// `faber` language, that a changed setting restarts it with the new path,
// and that a server that fails to start is reported, not thrown.
'use strict';

const assert = require('assert');
const Module = require('module');
const path = require('path');

const settings = { 'server.path': undefined, 'server.extraArgs': undefined };
const started = [];
const stopped = [];
const errors = [];
const commands = {};
let configListener;
let failStart = false;

const vscode = {
  workspace: {
    getConfiguration: (section) => {
      assert.strictEqual(section, 'faber');
      return { get: (key) => settings[key] };
    },
    onDidChangeConfiguration: (f) => {
      configListener = f;
      return { dispose() {} };
    },
  },
  window: {
    showErrorMessage: (m) => errors.push(m),
  },
  commands: {
    registerCommand: (name, f) => {
      commands[name] = f;
      return { dispose() {} };
    },
  },
};

class LanguageClient {
  constructor(id, name, serverOptions, clientOptions) {
    this.record = { id, name, serverOptions, clientOptions };
  }
  async start() {
    if (failStart) throw new Error('spawn faber ENOENT');
    started.push(this.record);
  }
  async stop() {
    stopped.push(this.record);
  }
}

const languageclient = { LanguageClient, TransportKind: { stdio: 0, ipc: 1, pipe: 2, socket: 3 } };

const load = Module._load;
Module._load = function (request, parent, isMain) {
  if (request === 'vscode') return vscode;
  if (request === 'vscode-languageclient/node') return languageclient;
  return load.call(this, request, parent, isMain);
};

async function main() {
  const ext = require(path.join(__dirname, '..', 'extension.js'));
  const context = { subscriptions: [] };

  await ext.activate(context);
  assert.strictEqual(started.length, 1, 'one server started on activation');
  const first = started[0];
  assert.strictEqual(first.id, 'faber');
  assert.deepStrictEqual(first.serverOptions.run, { command: 'faber', args: ['lsp'], transport: 0 });
  assert.deepStrictEqual(first.serverOptions.debug, first.serverOptions.run);
  assert.ok(
    first.clientOptions.documentSelector.some((s) => s.language === 'faber' && s.scheme === 'file'),
    'the client serves the faber language'
  );
  assert.ok(context.subscriptions.length >= 2, 'the command and the settings listener are disposed with the extension');
  assert.ok(commands['faber.restartServer'], 'the restart command is registered');

  // A changed server setting restarts the server with the new command line.
  settings['server.path'] = '/opt/faber/bin/faber';
  settings['server.extraArgs'] = ['--stdlib-dir', '/tmp/std'];
  await configListener({ affectsConfiguration: (s) => s === 'faber.server' || s === 'faber' });
  assert.strictEqual(stopped.length, 1, 'the old server is stopped');
  assert.strictEqual(started.length, 2);
  assert.deepStrictEqual(started[1].serverOptions.run, {
    command: '/opt/faber/bin/faber',
    args: ['lsp', '--stdlib-dir', '/tmp/std'],
    transport: 0,
  });

  // Another setting changes nothing.
  await configListener({ affectsConfiguration: (s) => s === 'editor' });
  assert.strictEqual(started.length, 2);

  // A server that cannot start is reported to the user.
  failStart = true;
  await commands['faber.restartServer']();
  assert.strictEqual(errors.length, 1);
  assert.ok(errors[0].includes('/opt/faber/bin/faber lsp') && errors[0].includes('ENOENT'), errors[0]);
  await ext.deactivate();
  assert.strictEqual(stopped.length, 2, 'the restart stopped the second server; after the failed start deactivate has none to stop');

  console.log('extension test: activation, restart on a setting, failed start: passed');
}

main().catch((err) => {
  console.error(err);
  process.exit(1);
});
