"""PV_PLUGIN_PATH pointing at the build's one plugin folder loads every RaySuite plugin.

Run: PV_PLUGIN_PATH=build/lib/paraview-5.11/plugins xvfb-run -a pvbatch test_plugin_path.py
"""
import os

import paraview.simple as pvs

import raysuite_testing as rt


def main():
    rt.check(os.environ.get("PV_PLUGIN_PATH") == rt.PLUGIN_DIR, "PV_PLUGIN_PATH must be the plugin folder")
    for proxy in ("ParticleNeighborhoods",):
        rt.check(hasattr(pvs, proxy), "%s not loaded through PV_PLUGIN_PATH" % proxy)


rt.run_test(main)
