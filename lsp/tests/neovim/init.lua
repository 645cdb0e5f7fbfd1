-- The scenario of lsp/tests/neovim.rs, run by a headless Neovim:
--
--   nvim --headless --clean -u lsp/tests/neovim/init.lua
--
-- It loads the documented setup (editors/neovim, `require('faber').setup`),
-- opens a copy of domains/tube_pull/tube_pull.fab, waits for the server's
-- first diagnostics, introduces an error (and a badly laid out line), waits
-- for the error's diagnostic, hovers over a stdlib predicate and jumps to its
-- definition, formats the file and writes everything it saw as JSON for the
-- Rust test to assert. It runs on Neovim 0.7 (Debian 12's) and uses the newer
-- names (`vim.lsp.get_clients`, `show_document`) where they exist.
--
-- Its inputs come from the environment:
--   FABER_NVIM_REPO  the repository (for editors/neovim)
--   FABER_NVIM_CMD   the server's executable (`faber`); `lsp` is appended
--   FABER_NVIM_FILE  the file to open
--   FABER_NVIM_OUT   where to write the JSON
--   FABER_NVIM_EDITS a JSON object: { error_line, error_text, layout_line, layout_text,
--                    definition_line, definition_col } (0-based lines and columns)
local env = vim.env
local out_path = env.FABER_NVIM_OUT
local result = { nvim = tostring(vim.version().major) .. '.' .. tostring(vim.version().minor) .. '.' .. tostring(vim.version().patch), steps = {} }
local TIMEOUT = 20000

local function write_result()
  local f = io.open(out_path, 'w')
  f:write(vim.fn.json_encode(result))
  f:close()
end

local function step(name)
  table.insert(result.steps, name)
end

-- The clients of a buffer (a list on 0.10 and later, a map by id before).
local function buf_clients(bufnr)
  if vim.lsp.get_clients then
    return vim.lsp.get_clients({ bufnr = bufnr })
  end
  return vim.lsp.buf_get_clients(bufnr)
end

local function all_clients()
  if vim.lsp.get_clients then
    return vim.lsp.get_clients()
  end
  return vim.lsp.get_active_clients()
end

local function jump_to(location, encoding)
  if vim.lsp.util.show_document then
    return vim.lsp.util.show_document(location, encoding, { focus = true })
  end
  return vim.lsp.util.jump_to_location(location, encoding)
end

local function buffer_text(bufnr)
  return table.concat(vim.api.nvim_buf_get_lines(bufnr, 0, -1, false), '\n') .. '\n'
end

-- Every textDocument/publishDiagnostics the client receives, in order.
local published = {}
local default_publish = vim.lsp.handlers['textDocument/publishDiagnostics']
vim.lsp.handlers['textDocument/publishDiagnostics'] = function(err, params, ctx, config)
  table.insert(published, { uri = params.uri, count = #params.diagnostics, version = params.version })
  return default_publish(err, params, ctx, config)
end

local function publications_for(uri)
  local n = 0
  local last
  for _, p in ipairs(published) do
    if p.uri == uri then
      n = n + 1
      last = p
    end
  end
  return n, last
end

local function simplify_diagnostics(bufnr)
  local list = {}
  for _, d in ipairs(vim.diagnostic.get(bufnr)) do
    table.insert(list, {
      lnum = d.lnum,
      col = d.col,
      end_lnum = d.end_lnum,
      end_col = d.end_col,
      severity = d.severity,
      code = d.code or (d.user_data and d.user_data.lsp and d.user_data.lsp.code) or vim.NIL,
      source = d.source or vim.NIL,
      message = d.message,
    })
  end
  return list
end

local function scenario()
  vim.o.hidden = true
  vim.opt.runtimepath:prepend(env.FABER_NVIM_REPO .. '/editors/neovim')
  require('faber').setup({ cmd = { env.FABER_NVIM_CMD, 'lsp' } })
  local edits = vim.fn.json_decode(env.FABER_NVIM_EDITS)

  vim.cmd('edit ' .. vim.fn.fnameescape(env.FABER_NVIM_FILE))
  local bufnr = vim.api.nvim_get_current_buf()
  local uri = vim.uri_from_bufnr(bufnr)
  result.filetype = vim.bo[bufnr].filetype
  result.uri = uri
  step('opened')

  -- The client attaches and the server initialises.
  local client
  local ok = vim.wait(TIMEOUT, function()
    for _, c in pairs(buf_clients(bufnr)) do
      if c.name == 'faber' and c.initialized then
        client = c
        return true
      end
    end
    return false
  end, 20)
  if not ok then
    error('the faber client did not attach and initialise within ' .. TIMEOUT .. ' ms')
  end
  result.offset_encoding = client.offset_encoding
  result.server_capabilities = {
    definition = client.server_capabilities.definitionProvider and true or false,
    formatting = client.server_capabilities.documentFormattingProvider and true or false,
  }
  step('attached')

  -- The first diagnostics of the untouched file.
  ok = vim.wait(TIMEOUT, function()
    return publications_for(uri) > 0
  end, 20)
  if not ok then
    error('no textDocument/publishDiagnostics for the opened file within ' .. TIMEOUT .. ' ms')
  end
  local _, first = publications_for(uri)
  result.initial_count = first.count
  result.initial = simplify_diagnostics(bufnr)
  step('initial diagnostics')

  -- An error, and a line laid out badly for the formatter to mend.
  local before = publications_for(uri)
  vim.api.nvim_buf_set_lines(bufnr, edits.error_line, edits.error_line + 1, false, { edits.error_text })
  vim.api.nvim_buf_set_lines(bufnr, edits.layout_line, edits.layout_line + 1, false, { edits.layout_text })
  result.edited_text = buffer_text(bufnr)
  ok = vim.wait(TIMEOUT, function()
    local n, last = publications_for(uri)
    return n > before and last.count > 0 and #vim.diagnostic.get(bufnr) > 0
  end, 20)
  if not ok then
    error('no diagnostics after the edit within ' .. TIMEOUT .. ' ms')
  end
  result.diagnostics = simplify_diagnostics(bufnr)
  step('error diagnostics')

  -- Go to the definition of a stdlib predicate, and jump there.
  local params = {
    textDocument = { uri = uri },
    position = { line = edits.definition_line, character = edits.definition_col },
  }
  -- Hover on the same name: the predicate's kind, sorts and doc comment.
  local hovers = vim.lsp.buf_request_sync(bufnr, 'textDocument/hover', params, TIMEOUT)
  for _, r in pairs(hovers or {}) do
    if r.err then
      error('textDocument/hover: ' .. vim.inspect(r.err))
    end
    if r.result then
      local lines = vim.lsp.util.convert_input_to_markdown_lines(r.result.contents)
      result.hover = table.concat(lines, '\n')
    end
  end
  step('hover')

  local responses = vim.lsp.buf_request_sync(bufnr, 'textDocument/definition', params, TIMEOUT)
  local locations = {}
  for _, r in pairs(responses or {}) do
    if r.err then
      error('textDocument/definition: ' .. vim.inspect(r.err))
    end
    local res = r.result
    if res and res.uri or res and res.targetUri then
      res = { res }
    end
    for _, l in ipairs(res or {}) do
      table.insert(locations, {
        uri = l.uri or l.targetUri,
        line = (l.range or l.targetSelectionRange).start.line,
        character = (l.range or l.targetSelectionRange).start.character,
      })
      if #locations == 1 then
        jump_to(l, client.offset_encoding)
      end
    end
  end
  result.definitions = locations
  if #locations > 0 then
    local jumped = vim.api.nvim_get_current_buf()
    local cursor = vim.api.nvim_win_get_cursor(0)
    result.jump = {
      file = vim.api.nvim_buf_get_name(jumped),
      line = cursor[1] - 1,
      text = vim.api.nvim_buf_get_lines(jumped, cursor[1] - 1, cursor[1], false)[1],
      filetype = vim.bo[jumped].filetype,
      perm = vim.fn.getfperm(vim.api.nvim_buf_get_name(jumped)),
    }
    -- The stdlib buffer attaches to the same server rather than a second one.
    vim.wait(TIMEOUT, function()
      return next(buf_clients(jumped)) ~= nil
    end, 20)
    local attached = {}
    for _, c in pairs(buf_clients(jumped)) do
      table.insert(attached, c.id)
    end
    result.jump.clients = attached
    result.jump.same_client = #attached == 1 and attached[1] == client.id
    vim.api.nvim_win_set_buf(0, bufnr)
  end
  step('definition')

  -- Format the whole document and apply the edits.
  local fparams = {
    textDocument = { uri = uri },
    options = { tabSize = 4, insertSpaces = true },
  }
  responses = vim.lsp.buf_request_sync(bufnr, 'textDocument/formatting', fparams, TIMEOUT)
  local n_edits = 0
  for _, r in pairs(responses or {}) do
    if r.err then
      error('textDocument/formatting: ' .. vim.inspect(r.err))
    end
    if r.result then
      n_edits = n_edits + #r.result
      vim.lsp.util.apply_text_edits(r.result, bufnr, client.offset_encoding)
    end
  end
  result.format_edits = n_edits
  result.formatted_text = buffer_text(bufnr)
  step('formatted')

  result.active_clients = #all_clients()
end

local function main()
  local ok, err = xpcall(scenario, debug.traceback)
  if not ok then
    result.error = tostring(err)
  end
  write_result()
  -- Stop the servers (shutdown and exit) before leaving.
  vim.lsp.stop_client(all_clients())
  vim.wait(2000, function()
    return #all_clients() == 0
  end, 20)
  vim.cmd('qall!')
end

vim.api.nvim_create_autocmd('VimEnter', { once = true, nested = true, callback = main })
