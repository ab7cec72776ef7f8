"""The batch command (``simplex_dual …`` on the command line) and its HTML report."""
