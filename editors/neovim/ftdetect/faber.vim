" faber domain files (for plugin managers that load ftdetect/ folders).
autocmd BufRead,BufNewFile *.fab setfiletype faber
