"""Applications: the command line (and, as they land, the HTTP API and the web page)."""
