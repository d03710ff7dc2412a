# Synthetic test-data generators: Python 3 scripts (numpy only), nothing to
# build.  See README.md.  The self-check runs as
#   python3 Data/test_generators.py --workdir <tmpdir>
# generate_volume.py and generate_shapes.py import generate_particles.py, which
# imports vtk_xml_stream.py, so install them together.
install(PROGRAMS generate_particles.py generate_shapes.py generate_volume.py
        DESTINATION share/RaySuite/Data)
install(FILES README.md vtk_xml_stream.py DESTINATION share/RaySuite/Data)
