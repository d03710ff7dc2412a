"""SSIM checks of the video tests with their negative controls (issue 22).

A video test compares the picture a client shows with the server's own
(lossless) picture at the same camera. Its threshold is set from the SSIM
measured on good frames, and the same test shows that plausible wrong
pictures fail it: the background only, the server's picture mirrored
(compare_images.wrong_pictures) and the picture of the previous camera step
(which the test renders itself).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "Tools"))
import compare_images  # noqa: E402

CONTROLS = ("background only", "mirrored")


def check_with_controls(picture, reference, threshold, previous_step=None, label="video frame", out_dir=None,
                        earlier=None, previous_below_threshold=True):
    """SSIM of `picture` against `reference` must reach `threshold`; each
    negative control must stay below it: background only, mirrored,
    `previous_step` (the reference picture one camera step earlier, when
    given) and the pictures of `earlier` ({name: picture}). Where a camera
    step changes the picture less than the codec does (previous_below_threshold
    False), the previous step is checked relatively instead: `picture` must be
    nearer (SSIM) to its own camera's reference than to the previous step's.
    Returns {what: SSIM}; raises AssertionError naming what failed."""
    scores = {"good": float(compare_images.ssim(picture, reference))}
    wrong = compare_images.wrong_pictures(reference)
    below = {what: wrong[what] for what in CONTROLS}
    below.update(earlier or {})
    if previous_step is not None and previous_below_threshold:
        below["previous camera step"] = previous_step
    for what, control in below.items():
        scores[what] = float(compare_images.ssim(control, reference))
    failures = []
    if previous_step is not None and not previous_below_threshold:
        scores["previous camera step"] = float(compare_images.ssim(previous_step, reference))
        scores["picture vs previous step"] = float(compare_images.ssim(picture, previous_step))
        if scores["picture vs previous step"] >= scores["good"]:
            failures.append("the %s is nearer to the previous camera step's picture (SSIM %.4f) than to its own "
                            "(%.4f)" % (label, scores["picture vs previous step"], scores["good"]))
    print("SSIM %s against the server's picture: %s (threshold %.3f)" %
          (label, ", ".join("%s %.4f" % kv for kv in scores.items()), threshold), flush=True)
    if scores["good"] < threshold:
        failures.append("the %s differs from the server's picture: SSIM %.4f < %.3f" % (label, scores["good"], threshold))
    for what in below:
        if scores[what] >= threshold:
            failures.append("negative control '%s' passes the threshold: SSIM %.4f >= %.3f"
                            % (what, scores[what], threshold))
    if failures and out_dir:
        base = os.path.join(out_dir, label.replace(" ", "_"))
        compare_images.write_png(base + "-picture.png", picture)
        compare_images.write_png(base + "-reference.png", reference)
    if failures:
        raise AssertionError("; ".join(failures))
    return scores
