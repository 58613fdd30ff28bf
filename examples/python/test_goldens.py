"""A user's golden tests with ssao.testing, run with pytest:

    PYTHONPATH=build/python python3 -m pytest examples/python

Each case must give its committed golden's bits, on the widest SIMD path with all cores and on the
scalar path with one thread; a mismatch fails with the buffer, the first differing pixel and the
largest difference, and leaves the actual and difference images in $SSAO_TEST_OUTPUT_DIR (default
./ssao-test-output). The goldens change only through record_goldens.py.
"""

import pytest

import ssao
from cases import CASES, golden_prefix, render_case


@pytest.mark.parametrize("name", CASES)
def test_matches_golden(name):
    ssao.testing.assert_matches_golden(render_case(name), golden_prefix(name))


@pytest.mark.parametrize("name", CASES)
def test_one_scalar_thread_gives_the_same_bits(name):
    frame = render_case(name, threads=1, path="scalar")
    ssao.testing.assert_matches_golden(frame, golden_prefix(name))
