"""Renders release the GIL: two Python threads render at once and get the bytes of one render."""

import threading

import ssao


def render_in_threads(count, *args, **kwargs):
    frames, errors = [None] * count, []
    start = threading.Barrier(count)

    def work(i):
        try:
            start.wait()
            frames[i] = ssao.render(*args, **kwargs)
        except Exception as e:  # reported below, in the test's thread
            errors.append(e)
    threads = [threading.Thread(target=work, args=(i,)) for i in range(count)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    return frames


def test_two_threads_give_the_bytes_of_one(shared_view):
    mesh, camera = shared_view("sponza")
    camera.width, camera.height = 320, 180
    one = ssao.render(mesh, camera, threads=1, samples=16)
    for frame in render_in_threads(2, mesh, camera, threads=1, samples=16):
        assert frame.hashes == one.hashes
        assert frame.ao.tobytes() == one.ao.tobytes()
        assert frame.depth.tobytes() == one.depth.tobytes()
    # Each thread again with two workers of its own.
    for frame in render_in_threads(2, mesh, camera, threads=2, samples=16):
        assert frame.hashes == one.hashes


def test_python_runs_while_a_render_runs(shared_view):
    # The frame refuses to be read while a render writes it: this thread sees that refusal only if
    # it runs Python while the other thread is inside the render, which needs the GIL released
    # there (the flag is set and cleared with the GIL held).
    mesh, camera = shared_view("sponza")
    camera.width, camera.height = 640, 360
    frame = ssao.Frame()
    worker = threading.Thread(target=ssao.render, args=(mesh, camera),
                              kwargs=dict(threads=1, samples=64, out=frame))
    refused = 0
    worker.start()
    while worker.is_alive():
        try:
            frame.width
        except RuntimeError as e:
            assert "being rendered into" in str(e)
            refused += 1
    worker.join()
    assert refused > 0
    assert frame.width == 640  # readable again, rendered
    # A second render into a busy frame is refused, not interleaved: tried once the frame is seen
    # busy (a render that got in would mean the first had already ended).
    worker = threading.Thread(target=ssao.render, args=(mesh, camera),
                              kwargs=dict(threads=1, samples=64, out=frame))
    worker.start()
    second = None
    while worker.is_alive() and second is None:
        try:
            frame.width
        except RuntimeError:
            try:
                ssao.render(mesh, camera, threads=1, samples=1, out=frame)
            except RuntimeError as e:
                second = e
    worker.join()
    assert second is not None and "out: the frame is being rendered into" in str(second)
    assert frame.hashes == ssao.render(mesh, camera, threads=1, samples=64).hashes
