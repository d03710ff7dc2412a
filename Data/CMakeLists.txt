# Synthetic test-data generators: Python 3 scripts (numpy only), nothing to
# build.  See README.md.  The self-check runs as
#   python3 Data/test_generators.py --workdir <tmpdir>
# generate_volume.py imports generate_particles.py, so install them together.
install(PROGRAMS generate_particles.py generate_volume.py
        DESTINATION share/RaySuite/Data)
install(FILES README.md DESTINATION share/RaySuite/Data)
