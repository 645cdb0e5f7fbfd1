-- faber for Neovim's built-in LSP client: `.fab` files get the filetype
-- `faber`, and each buffer of that filetype is attached to a `faber lsp`
-- server, one per project root (the nearest folder holding `.git`, else the
-- file's folder). On 0.8 and later it starts servers with `vim.lsp.start`;
-- on 0.7, which has no `vim.lsp.start`, with `vim.lsp.start_client` and
-- `vim.lsp.buf_attach_client`.
--
--   require('faber').setup({
--     cmd = { 'faber', 'lsp' },      -- the server's command line (default)
--     on_attach = function(client, bufnr) ... end,  -- your key maps
--     capabilities = nil,            -- e.g. from cmp_nvim_lsp
--   })
local M = {}

local uv = vim.uv or vim.loop

-- The nearest ancestor of `path`'s folder holding one of `markers`, else
-- that folder.
local function root_of(path, markers)
  local dir = vim.fn.fnamemodify(path, ':p:h')
  local cur = dir
  while cur and cur ~= '' do
    for _, m in ipairs(markers) do
      if uv.fs_stat(cur .. '/' .. m) then
        return cur
      end
    end
    local parent = vim.fn.fnamemodify(cur, ':h')
    if parent == cur then
      break
    end
    cur = parent
  end
  return dir
end

-- client ids by root folder
local clients = {}

-- The stdlib's modules, which the server writes as read-only copies (mode
-- 0444) and hands out as definitions: they belong to the server that sent
-- them. The mode is read rather than asked whether the file is writable,
-- which it is for root.
local function is_read_only(name)
  local perm = vim.fn.getfperm(name)
  return perm ~= '' and not perm:find('w')
end

-- Starts (or reuses) the server for `bufnr`'s root and attaches the buffer.
-- A read-only `.fab` file (a stdlib module reached by go to definition) is
-- attached to the most recently started server rather than starting one.
function M.attach(bufnr, opts)
  local name = vim.api.nvim_buf_get_name(bufnr)
  if name == '' then
    return nil
  end
  local root = root_of(name, opts.root_markers)
  local shared = is_read_only(name)
  local config = {
    name = 'faber',
    cmd = opts.cmd,
    root_dir = root,
    workspace_folders = {
      { uri = vim.uri_from_fname(root), name = root },
    },
    capabilities = opts.capabilities,
    on_attach = opts.on_attach,
    flags = { debounce_text_changes = 150 },
  }
  local id = clients[root]
  local client = id and vim.lsp.get_client_by_id(id)
  if shared and not client and M.last and vim.lsp.get_client_by_id(M.last) then
    id, client = M.last, vim.lsp.get_client_by_id(M.last)
  end
  if client and not client:is_stopped() then
    vim.lsp.buf_attach_client(bufnr, id)
    return id
  end
  if vim.lsp.start then
    -- 0.8 and later: reuses a client of the same name and root.
    id = vim.lsp.start(config, { bufnr = bufnr })
  else
    -- 0.7
    id = vim.lsp.start_client(config)
    if id then
      vim.lsp.buf_attach_client(bufnr, id)
    end
  end
  if not id then
    vim.notify('faber: could not start ' .. table.concat(opts.cmd, ' '), vim.log.levels.ERROR)
    return nil
  end
  clients[root] = id
  M.last = id
  return id
end

function M.setup(user)
  local opts = vim.tbl_extend('force', {
    cmd = { 'faber', 'lsp' },
    root_markers = { '.git' },
  }, user or {})
  local group = vim.api.nvim_create_augroup('faber', { clear = true })
  vim.api.nvim_create_autocmd({ 'BufRead', 'BufNewFile' }, {
    group = group,
    pattern = '*.fab',
    command = 'setfiletype faber',
  })
  vim.api.nvim_create_autocmd('FileType', {
    group = group,
    pattern = 'faber',
    callback = function(args)
      M.attach(args.buf, opts)
    end,
  })
end

return M
