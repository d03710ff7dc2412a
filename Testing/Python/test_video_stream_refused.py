"""stream_view refuses to return a dead stream: off loopback without a token
it raises a RuntimeError that says a token is needed (the server never
listens); with a token it streams.

Run: xvfb-run -a pvbatch test_video_stream_refused.py
"""
import paraview.simple as pvs

import raysuite_testing as rt


def main():
    pvs.LoadPlugin(rt.plugin_path("RaySuiteVideoDelivery"), remote=False, ns=globals())
    import raysuite_video
    view = pvs.CreateView("RenderView")
    view.ViewSize = [64, 48]
    pvs.Show(pvs.Sphere(), view)
    pvs.Render(view)
    try:
        stream = raysuite_video.stream_view(view, address="0.0.0.0")
    except RuntimeError as error:
        message = str(error)
    else:
        stream.close()
        raise AssertionError("0.0.0.0 without a token returned a stream on port %d" % stream.port)
    print("refused:", message)
    rt.check("needs a token" in message and "0.0.0.0" in message, "the error says why: %s" % message)
    stream = raysuite_video.stream_view(view, address="0.0.0.0", token="s3cret")
    rt.check(stream.port > 0, "with a token the server listens: port %d" % stream.port)
    stream.close()
    rt.finish_views()


rt.run_test(main)
