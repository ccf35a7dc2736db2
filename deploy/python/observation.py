"""The GraphProx featuriser in plain PyTorch: map + robot positions + goals to
the network inputs the C++ featuriser writes (common/features/featuriser.cc,
map_tensors.cc, parked_distances.cc; layout in feature_batch.h).

    from observation import GridMap, Featuriser
    grid = GridMap.from_movingai("warehouse.map")     # or GridMap(["..@.", ...])
    feats = Featuriser(grid, direction_channels=True, route_around_parked=True)
    inputs = feats.inputs([(x, y), ...], [(gx, gy), ...], done=None)

Positions and goals are (x, y) cells (x = column, y = row, origin top-left,
"north" is y - 1). `done` says which robots have arrived and parked on their
goal for good (classic MAPF); by default a robot is done when it stands on
its goal. Map characters: MovingAI's ('.', 'G', 'S' free; '@', 'O', 'T', 'W'
obstacles) plus '*' for a station cell (the warehouse generator's stations;
MovingAI has none). tests/python_policy_test.py checks this against the C++
featuriser, input for input.
"""

from collections import deque

import torch

NUM_ACTIONS = 5
ACTION_DX = (0, 0, 1, 0, -1)  # wait, north, east, south, west
ACTION_DY = (0, -1, 0, 1, 0)
NUM_BASE_NODE_CHANNELS = 9
NUM_DIRECTION_CHANNELS = 4
NUM_ROBOT_FEATURES = 11
# Node channels and robot features (features/feature_batch.h).
NODE_FREE, NODE_TYPE_BASE, NODE_DEGREE, NODE_ROBOT, NODE_GOAL, NODE_DONE_ROBOT = 0, 1, 5, 6, 7, 8
NODE_DIRECTION_BASE = 9
ROBOT_GOAL_DX, ROBOT_GOAL_DY, ROBOT_DISTANCE, ROBOT_DISTANCE_DELTA = 0, 1, 2, 3
ROBOT_AT_GOAL, ROBOT_X, ROBOT_Y = 8, 9, 10
AISLE, PICK, STATION, INTERSECTION = 0, 1, 2, 3  # NodeType
UNREACHABLE = -1

FREE_CHARS, OBSTACLE_CHARS, STATION_CHARS = ".GS", "@OTW", "*"


class GridMap:
    """The floor as a graph, numbered like common/warehouse/grid_map.h: every
    free cell is a node, in row-major order of the cells."""

    def __init__(self, rows):
        rows = [r.rstrip("\n") for r in rows]
        if not rows or any(len(r) != len(rows[0]) for r in rows) or not rows[0]:
            raise ValueError("a map is non-empty rows of equal length")
        self.height, self.width = len(rows), len(rows[0])
        self.rows = rows
        self.node_of_cell = [-1] * (self.width * self.height)
        self.cell_of_node = []
        station = []
        for y, row in enumerate(rows):
            for x, ch in enumerate(row):
                if ch in OBSTACLE_CHARS:
                    continue
                if ch not in FREE_CHARS and ch not in STATION_CHARS:
                    raise ValueError("unknown map character %r at x=%d y=%d" % (ch, x, y))
                self.node_of_cell[y * self.width + x] = len(self.cell_of_node)
                self.cell_of_node.append(y * self.width + x)
                station.append(ch in STATION_CHARS)
        self.num_nodes = len(self.cell_of_node)
        # next[v][a]: the node action a leads to, -1 off the map or into an obstacle.
        self.next = []
        self.node_type, self.degree = [], []
        for v, c in enumerate(self.cell_of_node):
            x, y = c % self.width, c // self.width
            row, beside_obstacle = [v], False
            for a in range(1, NUM_ACTIONS):
                nx, ny = x + ACTION_DX[a], y + ACTION_DY[a]
                inside = 0 <= nx < self.width and 0 <= ny < self.height
                u = self.node_of_cell[ny * self.width + nx] if inside else -1
                row.append(u)
                beside_obstacle |= inside and u < 0
            self.next.append(row)
            degree = sum(u >= 0 for u in row[1:])
            self.degree.append(degree)
            # station > pick (beside an obstacle) > intersection (3+ neighbours) > aisle
            self.node_type.append(STATION if station[v] else PICK if beside_obstacle else
                                  INTERSECTION if degree >= 3 else AISLE)

    @classmethod
    def from_movingai(cls, path):
        with open(path) as f:
            lines = f.read().splitlines()
        try:
            start = lines.index("map") + 1
        except ValueError:
            raise ValueError("%s: no 'map' line (not a MovingAI map)" % path) from None
        return cls(lines[start:])

    def node(self, xy):
        x, y = xy
        v = self.node_of_cell[y * self.width + x] if (0 <= x < self.width and
                                                      0 <= y < self.height) else -1
        if v < 0:
            raise ValueError("(%d, %d) is not a free cell of the map" % (x, y))
        return v

    def xy(self, node):
        c = self.cell_of_node[node]
        return c % self.width, c // self.width

    def distances(self, goal, blocked=None):
        """BFS distances from every node to `goal` (UNREACHABLE where none);
        nodes in `blocked` other than the goal are walls (UNREACHABLE)."""
        dist = [UNREACHABLE] * self.num_nodes
        dist[goal] = 0
        queue = deque([goal])
        while queue:
            v = queue.popleft()
            for u in self.next[v][1:]:
                if u >= 0 and dist[u] == UNREACHABLE and not (blocked and u in blocked):
                    dist[u] = dist[v] + 1
                    queue.append(u)
        return dist

    def diameter(self):
        return max(max(self.distances(v)) for v in range(self.num_nodes))


class Featuriser:
    """One scene in, the network inputs out (B = 1), as common/features does."""

    def __init__(self, grid, direction_channels=False, max_distance=0, route_around_parked=False):
        self.grid = grid
        self.direction_channels = direction_channels
        self.route_around_parked = route_around_parked
        self.channels = NUM_BASE_NODE_CHANNELS + (NUM_DIRECTION_CHANNELS if direction_channels
                                                  else 0)
        self.max_distance = max_distance or max(1, grid.diameter())
        self._tables = {}
        h, w, cells = grid.height, grid.width, grid.height * grid.width
        self.free_mask = torch.zeros(cells)
        static = torch.zeros(self.channels, cells)
        sources, targets = [], []
        for v, c in enumerate(grid.cell_of_node):
            self.free_mask[c] = 1.0
            static[NODE_FREE, c] = 1.0
            static[NODE_TYPE_BASE + grid.node_type[v], c] = 1.0
            static[NODE_DEGREE, c] = grid.degree[v] / 4.0
            for u in grid.next[v][1:]:
                if u >= 0:
                    sources.append(v)
                    targets.append(u)
        self.free_mask = self.free_mask.view(h, w)
        self.static = static
        self.cell_of_node = torch.tensor(grid.cell_of_node, dtype=torch.int64)
        self.edge_index = torch.tensor([sources, targets], dtype=torch.int64).view(2, -1)

    @classmethod
    def for_policy(cls, grid, info):
        """The featuriser a loaded policy reads (its "features" settings)."""
        features = info["model"].get("features", {})
        # Not implemented here: refuse rather than feed the network features
        # it was not trained on.
        for option in ("scale_free", "priority"):
            if features.get(option, False):
                raise ValueError(
                    f"this policy reads features.{option}, which the Python featuriser does not "
                    "implement (use the C++ featuriser, common/features/featuriser.h)")
        return cls(grid, bool(features.get("direction_channels", False)),
                   int(features.get("max_distance", 0)),
                   bool(features.get("route_around_parked", False)))

    def _table(self, goal, parked=frozenset()):
        key = (goal, parked)
        if key not in self._tables:
            self._tables[key] = self.grid.distances(goal, parked)
        return self._tables[key]

    def inputs(self, positions, goals, done=None):
        """The model inputs (a dict of tensors, B = 1) for robots at
        `positions` with `goals`, both (x, y) cells."""
        grid = self.grid
        pos = [grid.node(p) for p in positions]
        goal = [grid.node(g) for g in goals]
        if len(pos) != len(goal) or not pos:
            raise ValueError("need as many goals as positions, and at least one robot")
        done = [p == g for p, g in zip(pos, goal)] if done is None else [bool(d) for d in done]
        if len(done) != len(pos):
            raise ValueError("need one done flag per robot")
        n, cells, w, h = len(pos), grid.width * grid.height, grid.width, grid.height
        node = self.static.clone()
        robot = torch.zeros(n, NUM_ROBOT_FEATURES)
        mask = torch.zeros(n, NUM_ACTIONS, dtype=torch.uint8)
        robot_cell = torch.tensor([grid.cell_of_node[p] for p in pos], dtype=torch.int64)
        parked = frozenset(p for p, d in zip(pos, done) if d) if self.route_around_parked \
            else frozenset()
        fw, fh = torch.tensor(float(w)), torch.tensor(float(h))  # float32 arithmetic, as C++
        for i in range(n):
            cell, gcell = grid.cell_of_node[pos[i]], grid.cell_of_node[goal[i]]
            node[NODE_ROBOT, cell] = 1.0
            node[NODE_GOAL, gcell] = 1.0
            if done[i]:
                node[NODE_DONE_ROBOT, cell] = 1.0
            dist = self._table(goal[i])
            if parked and not done[i]:
                around = self._table(goal[i], parked)
                if around[pos[i]] != UNREACHABLE:  # walled off: the map distance
                    dist = around
            x, y, gx, gy = cell % w, cell // w, gcell % w, gcell // w
            f = robot[i]
            f[ROBOT_GOAL_DX] = torch.tensor(float(gx - x)) / fw
            f[ROBOT_GOAL_DY] = torch.tensor(float(gy - y)) / fh
            f[ROBOT_AT_GOAL] = 1.0 if done[i] or pos[i] == goal[i] else 0.0
            f[ROBOT_X] = torch.tensor(float(x)) / fw
            f[ROBOT_Y] = torch.tensor(float(y)) / fh
            d = dist[pos[i]]
            reachable = d != UNREACHABLE
            f[ROBOT_DISTANCE] = (torch.tensor(float(d)) / torch.tensor(float(self.max_distance))
                                 if reachable else 1.0)
            mask[i, 0] = 1
            for a in range(1, NUM_ACTIONS):
                u = grid.next[pos[i]][a]
                legal = not done[i] and u >= 0
                delta = (1 if dist[u] == UNREACHABLE else dist[u] - d) if legal and reachable \
                    else 0
                mask[i, a] = 1 if legal else 0
                f[ROBOT_DISTANCE_DELTA + a] = float(delta)
                if self.direction_channels and delta < 0:
                    node[NODE_DIRECTION_BASE + a - 1, cell] = 1.0
        return {
            "node": node.view(1, self.channels, h, w),
            "free_mask": self.free_mask,
            "cell_of_node": self.cell_of_node,
            "edge_index": self.edge_index,
            "robot": robot.unsqueeze(0),
            "robot_cell": robot_cell.unsqueeze(0),
            "robot_node": torch.tensor(pos, dtype=torch.int64).unsqueeze(0),
            "action_mask": mask.unsqueeze(0),
        }
