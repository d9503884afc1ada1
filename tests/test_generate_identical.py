"""Generated worlds stay bit-identical: a hash per seed over every kind mix, kept here.

The hashes in :data:`EXPECTED` were produced by running :func:`world_hash` on the code
before the per-kind drawing moved from ``arena/config/generate.py`` (one ``if kind == ...``
branch per kind over a fixed tuple of kinds) into the shape classes (``random`` and
``generate_rank`` on each shape): ``python tests/test_generate_identical.py`` printed them.
Moving code must not change a world, so they must not change either: a different hash
means a refactor changed the order of the random draws or the order the kinds are picked in.

Each seed draws its own generator settings (weights, size range, region, gap, thickness,
a fixed layout seed for some) and hashes the exact ``repr`` (every float to the last bit)
of the obstacles placed for each of the 15 non-empty mixes of rect, circle, polygon, line.
"""

from __future__ import annotations

import hashlib
import itertools
import random
from dataclasses import replace
from types import MappingProxyType

import pytest

from arena.config import load_scenario_text
from arena.config.generate import GenerateSpec, place_obstacles

TEXT = """
world:
  size: [6, 5]
  obstacles: [{type: circle, center: [3, 2.5], radius: 0.4, behavior: {type: patrol, points: [[3, 2.5], [4, 2.5]],
                speed: 0.1}}]
robots:
  - {pose: [1, 1, 0], goals: [[5, 4], [5, 1]], model: {shape: {type: circle, radius: 0.2},
     drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
  - {pose: [1, 4, 0], model: {shape: {type: rect, size: [0.4, 0.3]},
     drive: {type: differential, wheel_radius: 0.05, axle_half_length: 0.1}}}
"""

ALL = ("rect", "circle", "polygon", "line")
MIXES = [mix for n in range(1, 5) for mix in itertools.combinations(ALL, n)]
SEEDS = range(200)


def world_hash(spec, seed: int) -> str:
    """The first 16 hex digits of a SHA-256 over the obstacles placed for ``seed`` under
    each of :data:`MIXES`, with settings drawn from ``seed`` (by Python's ``random``, not
    the generator's stream)."""
    draw = random.Random(seed)
    digest = hashlib.sha256()
    for mix in MIXES:
        lo = draw.uniform(0.05, 0.6)
        region = None if draw.random() < 0.5 else (draw.uniform(0, 1), draw.uniform(0, 1),
                                                   draw.uniform(4, 6), draw.uniform(3.5, 5))
        gen = GenerateSpec(count=6, shapes=MappingProxyType({k: float(draw.randint(1, 4)) for k in mix}),
                           size=(lo, lo + draw.uniform(0.0, 1.0)), region=region,
                           clearance=draw.uniform(0.0, 0.3), gap=draw.uniform(0.0, 0.2),
                           thickness=draw.uniform(0.02, 0.3), attempts=draw.randint(5, 30),
                           seed=draw.randrange(2 ** 40) if draw.random() < 0.2 else None)
        shapes = place_obstacles(replace(spec.world, generate=gen), spec.robots, seed)
        digest.update(repr((mix, shapes)).encode())
    return digest.hexdigest()[:16]


@pytest.fixture(scope="module")
def spec():
    return load_scenario_text(TEXT)


EXPECTED = {
    0: '603eea4f78e2627f', 1: '8059aac3367648b1', 2: '5fe21c4812b20230', 3: '3a9e420e9c93e190',
    4: 'b7b10ea73ba819fc', 5: '8e0b82b3ef40c6c9', 6: 'a2aa10dbd28cc0d8', 7: 'f26562c224355f06',
    8: 'ab299d33aa13445c', 9: '6ad9653fcc6d344a', 10: '9b598c25e762e50f', 11: 'e25284be2f17d894',
    12: '59f8f442a81cccc2', 13: 'adc5563eb4339dcd', 14: '611603204028aa92', 15: '38bb99daae8b95bd',
    16: '920ac8a848212f6b', 17: '791a42d02e423738', 18: 'e4b5dc47978d082c', 19: '21b9e65fbc8ad277',
    20: '043745aa94840ae8', 21: 'bae3b9fef733c774', 22: 'ff4b6abded1b5cf3', 23: '2d4eefe60a49b734',
    24: '3426c33fdcdde5a8', 25: '1ddf5242c666b2b6', 26: '14d285521dffec8e', 27: '03594d8f86e37452',
    28: 'be4293104c5c0c79', 29: 'd0c8aa5901544a8c', 30: '9e8b626c43f4d858', 31: '9a10953821828bd5',
    32: '884e6ca5248c81bb', 33: 'ebf8d55b2db535de', 34: '5cdee3e3d0b16f88', 35: 'cc2107330f34fd55',
    36: 'cc14896181d2117a', 37: '67a0da0953409969', 38: '15ee03d6e05a4b8c', 39: 'aaaa1f487e849967',
    40: '43e18591891b4593', 41: '160ae2e869e6b524', 42: 'ca2c7083b864d659', 43: 'f1a08e460c0aaa5c',
    44: '9813eabbd2523087', 45: '94a1530f528adac1', 46: '04587735acf7314c', 47: '7f18f36c72e10ec9',
    48: '4a6313d6aa539fc0', 49: 'f5722d3f24db4cd3', 50: 'd9ed2c445cfccf31', 51: 'e41070df883b2a09',
    52: 'afa0463489a80f35', 53: '5ceecf54b1eb0b75', 54: '449529f594de7682', 55: 'cb5c45ff2593276b',
    56: '1de4a0509c55ccec', 57: 'b45675b84b81dcff', 58: '6a8048562bd078a4', 59: '4531b1f9a38e4192',
    60: 'dc70a4e77bdddc10', 61: '5cd5ac49d104ec55', 62: '47e0fb3673f58ea9', 63: 'eaa831003d94ab46',
    64: '73f46cc1b57411f8', 65: 'fe708334407e7d12', 66: '89c0c61ac73b34a2', 67: 'd891c02f549efcf3',
    68: '54fba3ce286e5cb9', 69: 'd21efdc3fd3dfcd4', 70: '54354a88700137cc', 71: '7bffc91cfa0e0389',
    72: 'fece93fb9833acbf', 73: '208c208c97cc3c8b', 74: '5bef97b3428cb5e4', 75: 'ff4926debf86e66d',
    76: 'af2f476643484566', 77: '4c66aad5cf606588', 78: 'cbbe374655962e23', 79: '4ef87f7995060fa3',
    80: 'ca641e6e04849d49', 81: 'cfd61c9c5d516339', 82: 'e5a1db0c7ccc8af4', 83: 'e2a1310eaa00abac',
    84: '64693887ecbb0724', 85: '4e61b51689738c58', 86: '1e840effb77c970c', 87: '861134b7a7aedb33',
    88: 'bb78d8f194289056', 89: 'bbeee979f4c87364', 90: '61e3ed52b2e962a1', 91: '64ea5629f27a2bda',
    92: 'eef4ae97d0163465', 93: '1a0a052c7cbccdde', 94: 'fe2fb6c2c17cd3b4', 95: '80a01cb9b72adce5',
    96: '1f1b70de29b7c511', 97: '46d3db80c905cdee', 98: '60b717847a31bf44', 99: '4d1fdf7dabca46e3',
    100: 'b975b2a12e0af9a7', 101: 'c9392c97ae33b5dc', 102: 'b3d1f97bd75b7877', 103: 'd02cbee21e6f7138',
    104: 'c28229d7df7e87a4', 105: 'fac12df32ca7f53f', 106: '1554ca5036724af6', 107: '916558fa68ffb88b',
    108: '80008d3952aa7e51', 109: '40173d2154c3905d', 110: '44e07e69b8d18605', 111: '2879abbb5e9b5bb1',
    112: '855c88ac9a364031', 113: 'a774194edec58c07', 114: '2bf9a7a734bc66ec', 115: '323864836f718a1e',
    116: '808a613540bbb4db', 117: '8c810260674ef54c', 118: '70f0ff3aec5a5609', 119: '41067007f8839840',
    120: '696fb370c42c4fb8', 121: '5abeca4a72405801', 122: '9d0c4665cf8142f7', 123: '188313d9e0470c1d',
    124: '658f92275580b120', 125: 'fed8a0279f19c139', 126: '3a87e884dd87049a', 127: '6ad0276aefff40d9',
    128: '5ee0d9fac8557e0f', 129: '3743f903f4bf3faa', 130: 'c48797754f9d4e32', 131: '993616549e3788d5',
    132: '00f958b553c04e5a', 133: 'fa900ee33ec06cda', 134: '67ec9794db2a4eb5', 135: '3b682c66a00c88fd',
    136: '7fdfc4e8168de5f9', 137: 'dc108edc90f973c4', 138: '84b13240b74afe0e', 139: '7032dc1e9171ed85',
    140: 'fbaabc5e176be8ab', 141: '0fff18e03f46e3c9', 142: 'd9d189b2c43308d5', 143: 'cb1a1d69e0d06e13',
    144: '1ba69cb0d7e2a5c7', 145: '83e9ce1afc1528f9', 146: '226b485e5fdebe0f', 147: 'a0d4d0e5abe63075',
    148: 'a5ec093f49d3df3f', 149: '7c3e7476f0f658e0', 150: 'edcee8b75ba4957c', 151: '67e2780ad26cef93',
    152: 'ff9f22e3f9f67a1e', 153: '891fcbdf3de5825b', 154: 'aa8ff93920215b15', 155: 'b57a12d08a194fb4',
    156: 'c3481f9c133e8bc5', 157: 'ab331abeae7c12ca', 158: '0067cf2060545d65', 159: 'd5f40f0fad934651',
    160: '06441f417391df9a', 161: 'e42829eb4cd0b6d2', 162: '52814e86ae6ab6c6', 163: '7f7466fa1212ffee',
    164: '2e428b392374dc14', 165: '17298b82b30836ed', 166: '14b9c32df6565122', 167: '53053423844dd909',
    168: 'b06391219b9163a8', 169: '50e53c390c33387d', 170: '5df5fd9b14cf4adc', 171: '3bdf4319947e0631',
    172: '15c0f9a94b572480', 173: 'ca830586a28d4393', 174: '40323223cfe842a4', 175: '09faf561c0e503d9',
    176: 'd0aeb7ee29341857', 177: '78282b00345f1827', 178: '376e7ff7d250ffb8', 179: '9e4ca836342405a6',
    180: 'f55d49489d470695', 181: '05cc9acd4a36db9c', 182: '2a54df8c2212c193', 183: 'bc089776aa0e8fcd',
    184: '57ca9350cebf127d', 185: '3c44ba416feb8a45', 186: 'f82c154c574b464c', 187: '2e55b8011a1d7254',
    188: 'b23f85feae4bc486', 189: 'e8a3ee10a95ee276', 190: '27217c656e1fc61e', 191: '4a9d0e111073077a',
    192: '27ff4bd54a93356a', 193: '7f4f6a3b620d5d4c', 194: '72920f3120957605', 195: 'ec45722e960a07e7',
    196: 'd0169374141e745f', 197: 'adb32561bb1bd92b', 198: '37151809a3fd7f88', 199: '45c887dbe6903162',
}


def test_generated_worlds_are_bit_identical_to_the_recorded_hashes(spec):
    assert len(EXPECTED) == len(SEEDS)
    got = {seed: world_hash(spec, seed) for seed in SEEDS}
    changed = [seed for seed in SEEDS if got[seed] != EXPECTED[seed]]
    assert not changed, f"generated worlds changed for seeds {changed[:10]}"


if __name__ == "__main__":   # print the table of EXPECTED from the code as it is
    scenario = load_scenario_text(TEXT)
    row = []
    for s in SEEDS:
        row.append(f"{s}: {world_hash(scenario, s)!r},")
        if len(row) == 4:
            print("    " + " ".join(row))
            row = []
    if row:
        print("    " + " ".join(row))
