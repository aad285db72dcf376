"""What Env and VectorEnv share as owners of one C++ object: close() releases it (a second
close does nothing), ``with`` closes it, and _native() hands it out or raises once closed."""


class NativeOwner:
    _native_attr = ""  # the attribute that holds the C++ object
    closed = False

    def _closed_name(self) -> str:  # "tetris: the environment", "VectorEnv('tetris')"
        raise NotImplementedError

    def close(self):
        """Releases the C++ object (and its threads); a second close does nothing."""
        setattr(self, self._native_attr, None)
        self.closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def _native(self):
        if self.closed:
            raise RuntimeError(f"{self._closed_name()} is closed; make a new one")
        return getattr(self, self._native_attr)
