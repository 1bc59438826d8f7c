"""The nausicaa command line (typer): parse, call the library, print."""
