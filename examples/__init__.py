"""The four planning scenarios of thesis Sec. 3.3.3 as scene files (package data)."""
