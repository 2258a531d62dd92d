# expect: plan 0
# expect: simulate 0 hits=0
name: nearly_collinear_threats
description: >
  20 threats within 1e-12 m of a line. Thin Delaunay faces put circumcentres far away, where a rounded construction lands on the wrong side; this crashed the road graph.
field: {x_min: 0, y_min: 0, x_max: 20, y_max: 10}
threats:
  - {id: T1, position: [6.2466236514476936, 5.2468979276237633], lethal_radius: 0.05}
  - {id: T2, position: [17.683869145796905, 4.4945533855241653], lethal_radius: 0.05}
  - {id: T3, position: [4.3165759534345733, 5.3738568927268107], lethal_radius: 0.05}
  - {id: T4, position: [12.575324991371982, 4.830594551603471], lethal_radius: 0.05}
  - {id: T5, position: [13.764416168789804, 4.752375870555567], lethal_radius: 0.05}
  - {id: T6, position: [4.0431705838495429, 5.3918415585005457], lethal_radius: 0.05}
  - {id: T7, position: [3.2430738261969028, 5.4444721004495618], lethal_radius: 0.05}
  - {id: T8, position: [10.707173758026542, 4.9534819535499004], lethal_radius: 0.05}
  - {id: T9, position: [8.9710996009125417, 5.0676812961652349], lethal_radius: 0.05}
  - {id: T10, position: [3.1575210357261891, 5.4500997819576522], lethal_radius: 0.05}
  - {id: T11, position: [4.21746410433337, 5.3803764921151016], lethal_radius: 0.05}
  - {id: T12, position: [2.9220130950055525, 5.4655915464659701], lethal_radius: 0.05}
  - {id: T13, position: [15.213648613127198, 4.6570450393454124], lethal_radius: 0.05}
  - {id: T14, position: [6.5155606932981289, 5.2292071894381964], lethal_radius: 0.05}
  - {id: T15, position: [3.843850853887421, 5.4049528544890642], lethal_radius: 0.05}
  - {id: T16, position: [17.19821093504175, 4.5265000902065138], lethal_radius: 0.05}
  - {id: T17, position: [9.1253928107893465, 5.0575318546418195], lethal_radius: 0.05}
  - {id: T18, position: [15.102046015669149, 4.6643862829274614], lethal_radius: 0.05}
  - {id: T19, position: [14.210611756862139, 4.7230250259347182], lethal_radius: 0.05}
  - {id: T20, position: [12.890400202414018, 4.8098688344283467], lethal_radius: 0.05}
vehicles:
  - {id: A, start: [0.5, 0.5], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19.5, 9.5]}
  - {id: B, start: [0.5, 9.5], heading_deg: 0, v_min: 1.0, v_max: 1.5, psi_dot_max_deg: 60, target: [19.5, 0.5]}
