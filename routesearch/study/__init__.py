"""The study of the paper: its printed data read critically, the audit, tables, report, figures.

The top library layer: it may import every layer below it, and nothing imports it but the CLI.
"""
