"""The ``attlab`` command line: list, run and validate scenarios (the server and the live
lab add their own commands)."""
