# Runner, spec and CLI tests.
