"""The named parts :func:`sim.model.build` composes a vehicle model from: the bodies of a car,
its suspension, the wheel–rail contact, the track frames a body moves in, the wind load and the
rules that end a run early. Each adds its elements to an exudyn system and returns what the run
needs of them; a train is the same parts for more cars plus the connections between them."""
