# Reports (Markdown, CSV, SVG); depends on stats/ and on the results-folder reader of lib/.
