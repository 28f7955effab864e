"""The paper's printed data, transcribed exactly as printed (see README.md in this folder)."""
