# generators are Python scripts, see README.md
