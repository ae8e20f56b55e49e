"""libvtbstruct through ctypes (issue 25: Python must reach the structure
model).  No binding yet: the C ABI called directly, a 30 m span under a
point load against P a^2 b^2 / (3 EI L) (plus
the bearings' settlement), and a status code's message.

Environment: VTBS_LIBRARY = the built libvtbstruct.so.
"""
import ctypes
import math
import os
import unittest


class Ctypes(unittest.TestCase):
    def test_point_load(self):
        lib = ctypes.CDLL(os.environ.get('VTBS_LIBRARY', 'build/structure/libvtbstruct.so'))
        lib.vtbs_strerror.restype = ctypes.c_char_p
        lib.vtbs_deck_create.argtypes = [ctypes.c_double, ctypes.c_int,
                                         ctypes.POINTER(ctypes.c_double), ctypes.c_int,
                                         ctypes.POINTER(ctypes.c_void_p)]
        lib.vtbs_deck_set.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_double]
        lib.vtbs_deck_add_bearing.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_int,
                                              ctypes.c_int, ctypes.c_double, ctypes.c_double,
                                              ctypes.c_double, ctypes.POINTER(ctypes.c_int)]
        lib.vtbs_deck_add_load.argtypes = [ctypes.c_void_p] + [ctypes.c_double] * 4
        lib.vtbs_deck_solve_static.argtypes = [ctypes.c_void_p]
        dp = ctypes.POINTER(ctypes.c_double)
        lib.vtbs_deck_displacement.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double,
                                               dp, dp, dp]
        lib.vtbs_deck_free.argtypes = [ctypes.c_void_p]
        span = (ctypes.c_double * 1)(30.0)
        deck = ctypes.c_void_p()
        self.assertEqual(lib.vtbs_deck_create(0.0, 1, span, 1, ctypes.byref(deck)), 0)
        EI, P, a, b = 2e11, 2e5, 10.0, 20.0
        self.assertEqual(lib.vtbs_deck_set(deck, 1, EI), 0)          # VTBS_EI
        # elements of 0.5 m put a node under the load: Hermite elements are
        # exact at the nodes (0.6 m ones give 1.8e-6 there, interpolated)
        self.assertEqual(lib.vtbs_deck_set(deck, 11, 0.5), 0)        # VTBS_ELEMENT_LENGTH
        self.assertEqual(lib.vtbs_deck_set(deck, 8, 1.7), -2)        # share > 1: VTBS_E_INVALID
        self.assertEqual(lib.vtbs_strerror(-2), b'invalid argument')
        kz = 5e10
        self.assertEqual(lib.vtbs_deck_add_bearing(deck, 0, 0, 0, 1e9, kz, math.inf, None), 0)
        self.assertEqual(lib.vtbs_deck_add_bearing(deck, 1, 0, 1, 0.0, kz, math.inf, None), 0)
        self.assertEqual(lib.vtbs_deck_add_load(deck, a, 0.0, P, 0.0), 0)
        self.assertEqual(lib.vtbs_deck_solve_static(deck), 0)
        w = ctypes.c_double()
        self.assertEqual(lib.vtbs_deck_displacement(deck, a, 0.0, None, ctypes.byref(w), None), 0)
        L = 30.0
        # the formula plus the bearings' settlement R/kz, a rigid-body line
        z0, z1 = -P * b / L / kz, -P * a / L / kz
        want = -P * a * a * b * b / (3 * EI * L) + z0 + (z1 - z0) * a / L
        print(f'deflection under the load {w.value * 1e3:.9f} mm, formula {want * 1e3:.9f} mm')
        self.assertAlmostEqual(w.value / want, 1.0, delta=1e-9)
        lib.vtbs_deck_free(deck)


if __name__ == '__main__':
    unittest.main()
