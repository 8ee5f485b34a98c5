#!/usr/bin/env python3
"""HPP's own graphs of the problems of this folder, for `agimus diff-graph`.

Builds each problem's constraint graph with HPP's factory (pip install hpp-manipulation
hpp-python example-robot-data hpp-environments; hpp 9.0.2) from the same grippers,
handles, contacts, masks and rules as the task files here, and writes
`<problem>/hpp-graph.json` in HPP's graph-export vocabulary (that of
../../../shared/hpp-golden). The scripts place spheres and cylinders with transformation
constraints; here, as in the task files, each has a contact polygon on the ground plane
(added to its SRDF text), which gives the same graph.

Run with the PyPI share folder and ../../../shared/hpp-suite on ROS_PACKAGE_PATH, and
HPP's libraries on LD_LIBRARY_PATH (<venv>/lib/python3.*/site-packages/cmeel.prefix/lib).
"""
import json
import os
import re
import sys

import numpy as np
import pinocchio as pin
from pyhpp.manipulation import Device, Graph, Problem
from pyhpp.manipulation.urdf import loadModel, loadModelFromString
from pyhpp.manipulation.constraint_graph_factory import ConstraintGraphFactory, Rule

SHARE = os.environ.get("AGIMUS_PYPI_SHARE") or next(
    p for p in os.environ["ROS_PACKAGE_PATH"].split(":") if os.path.isdir(os.path.join(p, "example-robot-data"))
)
HERE = os.path.dirname(os.path.abspath(__file__))
ERD = SHARE + "/example-robot-data/robots"
ENV = SHARE + "/hpp_environments"
TUT = os.path.join(HERE, "../../../shared/hpp-suite/hpp_tutorial")


def se3(xyz=(0, 0, 0), q=(0, 0, 0, 1)):
    return pin.XYZQUATToSE3(np.array(list(xyz) + list(q), dtype=float))


def report(name, g, path=None):
    st=g.getStateNames(); tr=g.getTransitionNames()
    wp=[s for s in st if re.search(r'_(pregrasp|intersec|preplace)$',s)]
    print(name, len(st)-len(wp), len(wp), len(tr), flush=True)
    cn=lambda l: sorted(c.function().name() if hasattr(c,'function') else str(c) for c in l)
    states=[dict(name=s, numerical_constraints=cn(g.getNumericalConstraintsForState(g.getState(s)))) for s in sorted(st)]
    trans=[]
    for t in sorted(tr):
        T=g.getTransition(t)
        a,b=g.getNodesConnectedByTransition(T)
        w=g.getWeight(T)
        if w >= 2**63:  # the binding returns HPP's signed weight as unsigned
            w -= 2**64
        d=dict(name=t, **{'from':a,'to':b}, weight=w, is_waypoint_edge=bool(T.isWaypointTransition()),
               n_waypoints=T.nbWaypoints() if T.isWaypointTransition() else 0,
               containing_state=g.getContainingNode(T), short=bool(g.isShort(T)),
               path_constraints=cn(g.getNumericalConstraintsForEdge(T)))
        if T.isWaypointTransition():
            d['waypoint_sub_transitions']=[T.waypoint(i).name() for i in range(T.nbWaypoints()+1)]
        trans.append(d)
    counts=dict(states=len(st), grasp_states=len(st)-len(wp), waypoint_states=len(wp), transitions=len(tr))
    doc = dict(case=name, peer='HPP (hpp-manipulation / hpp-python 9.0.2 ConstraintGraphFactory)', counts=counts, states=states, transitions=trans)
    with open(path or os.path.join(HERE, name, 'hpp-graph.json'), 'w') as out:
        json.dump(doc, out, indent=1)
        out.write('\n')
    return st,tr

def baxter():
    d=Device('baxter-manip')
    loadModel(d,0,'baxter','anchor',ERD+'/baxter_description/urdf/baxter.urdf',ERD+'/baxter_description/srdf/baxter_manipulation.srdf',se3((0,0,0.926)))
    loadModel(d,0,'table','anchor',TUT+'/urdf/table.urdf',TUT+'/srdf/table.srdf',se3())
    for i in range(2):
        loadModel(d,0,f'box{i}','freeflyer',ENV+'/urdf/baxter_benchmark/box.urdf',ENV+'/srdf/baxter_benchmark/box.srdf',se3())
    p=Problem(d); g=Graph('graph',d,p); f=ConstraintGraphFactory(g)
    f.setGrippers(['baxter/r_gripper','baxter/l_gripper'])
    f.environmentContacts(['table/pancake_table_table_top'])
    f.setObjects(['box0','box1'],[['box0/handle2'],['box1/handle2']],[['box0/box_surface'],['box1/box_surface']])
    f.setRules([Rule(['.*'],['.*'],True)])
    f.generate()
    return report('baxter-manipulation-boxes',g)

def pr2():
    d=Device('pr2-box')
    loadModel(d,0,'pr2','planar',ERD+'/pr2_description/urdf/pr2.urdf',ERD+'/pr2_description/srdf/pr2_manipulation.srdf',se3())
    loadModel(d,0,'box','freeflyer',TUT+'/urdf/box.urdf',TUT+'/srdf/box.srdf',se3())
    loadModel(d,0,'kitchen_area','anchor',TUT+'/urdf/kitchen_area.urdf',TUT+'/srdf/kitchen_area.srdf',se3())
    p=Problem(d); g=Graph('graph',d,p); f=ConstraintGraphFactory(g)
    f.setGrippers(['pr2/l_gripper','pr2/r_gripper'])
    f.environmentContacts(['kitchen_area/pancake_table_table_top'])
    f.setObjects(['box'],[['box/handle','box/handle2']],[['box/box_surface']])
    f.setRules([Rule([""],[""],True)])
    f.generate()
    return report('pr2-manipulation-two-hand',g)

def construction():
    def with_contact(t,z):
        c=f'''<contact name="bottom"><link name="base_link"/><point>-0.005 -0.005 {-z} -0.005 0.005 {-z} 0.005 0.005 {-z} 0.005 -0.005 {-z}</point><shape>4 0 1 2 3</shape></contact>\n</robot>'''
        return t.replace('</robot>',c)
    ground_srdf='''<robot name="ground"><contact name="top"><link name="ground_base"/><point>-1 -0.5 0 1 -0.5 0 1 0.5 0 -1 0.5 0</point><shape>4 0 1 2 3</shape></contact></robot>'''
    d=Device('2ur5-sphere')
    loadModel(d,0,'r0','anchor',ERD+'/ur_description/urdf/ur3_gripper.urdf',ERD+'/ur_description/srdf/ur3_gripper.srdf',se3((-0.25,0,0)))
    loadModel(d,0,'r1','anchor',ERD+'/ur_description/urdf/ur3_gripper.urdf',ERD+'/ur_description/srdf/ur3_gripper.srdf',se3((0.25,0,0),(0,0,1,0)))
    loadModelFromString(d,0,'ground','anchor',open(ENV+'/urdf/construction_set/ground.urdf').read(),ground_srdf,se3())
    for i in range(2):
        loadModelFromString(d,0,f'sphere{i}','freeflyer',open(ENV+'/urdf/construction_set/sphere.urdf').read(),with_contact(open(ENV+'/srdf/construction_set/sphere.srdf').read(),0.025),se3())
    for i in range(2):
        loadModelFromString(d,0,f'cylinder{i}','freeflyer',open(ENV+'/urdf/construction_set/cylinder_08.urdf').read(),with_contact(open(ENV+'/srdf/construction_set/cylinder_08.srdf').read(),0.025),se3())
    grippers=['cylinder0/magnet0','cylinder1/magnet0','cylinder0/magnet1','cylinder1/magnet1','r0/gripper','r1/gripper']
    objects=['sphere0','sphere1','cylinder0','cylinder1']
    hpo=[['sphere0/handle','sphere0/magnet'],['sphere1/handle','sphere1/magnet'],['cylinder0/handle'],['cylinder1/handle']]
    cpo=[[o+'/bottom'] for o in objects]
    seq=[]; gr={}
    seq.append(dict(gr))
    gr['r0/gripper']='sphere0/handle'; seq.append(dict(gr))
    gr['r1/gripper']='cylinder0/handle'; seq.append(dict(gr))
    gr['cylinder0/magnet0']='sphere0/magnet'; seq.append(dict(gr))
    del gr['r0/gripper']; seq.append(dict(gr))
    gr['r0/gripper']='sphere1/handle'; seq.append(dict(gr))
    gr['cylinder0/magnet1']='sphere1/magnet'; seq.append(dict(gr))
    del gr['r0/gripper']; seq.append(dict(gr))
    del gr['r1/gripper']; seq.append(dict(gr))
    rules=[]
    for st in seq:
        gs=list(st.keys()); hs=[st[k] for k in gs]
        for x in grippers:
            if x not in gs: gs.append(x)
        hs += (len(gs)-len(hs))*['^$']
        rules.append(Rule(grippers=gs, handles=hs, link=True))
    p=Problem(d); g=Graph('assembly',d,p); f=ConstraintGraphFactory(g)
    f.setGrippers(grippers)
    f.environmentContacts(['ground/top'])
    f.setObjects(objects,hpo,cpo)
    f.setRules(rules)
    f.generate()
    return report('construction-set',g)


def ur3_spheres():
    def sphere_srdf(z):
        t=open(ENV+'/srdf/construction_set/sphere.srdf').read()
        contact=f'''<contact name="bottom"><link name="base_link"/><point>-0.005 -0.005 {-z} -0.005 0.005 {-z} 0.005 0.005 {-z} 0.005 -0.005 {-z}</point><shape>4 0 1 2 3</shape></contact>\n</robot>'''
        return t.replace('</robot>', contact)
    ground_srdf='''<robot name="ground"><contact name="top"><link name="ground_base"/><point>-1 -0.5 0 1 -0.5 0 1 0.5 0 -1 0.5 0</point><shape>4 0 1 2 3</shape></contact></robot>'''
    d=Device('ur3-spheres')
    loadModel(d,0,'ur3','anchor',ERD+'/ur_description/urdf/ur3_gripper.urdf',ERD+'/ur_description/srdf/ur3_gripper.srdf',se3())
    for i in range(2):
        loadModelFromString(d,0,f'sphere{i}','freeflyer',open(ENV+'/urdf/construction_set/sphere.urdf').read(),sphere_srdf(0.02),se3())
    loadModelFromString(d,0,'ground','anchor',open(ENV+'/urdf/construction_set/ground.urdf').read(),ground_srdf,se3())
    for i in range(2):
        h=d.handles()[f'sphere{i}/handle']
        h.mask=[True,True,True,False,True,True]
    p=Problem(d)
    g=Graph('manipulation',d,p)
    f=ConstraintGraphFactory(g)
    f.setGrippers(['ur3/gripper'])
    f.environmentContacts(['ground/top'])
    f.setObjects(['sphere0','sphere1'],[['sphere0/handle'],['sphere1/handle']],[['sphere0/bottom'],['sphere1/bottom']])
    f.setPreplaceGuide(True)
    f.generate()
    return report('ur3-spheres', g)


def dual_arm_always_held():
    """The two UR5 arms and bar of examples/dual-arm-handover with rules refusing `free`
    (tests/in/dual-arm-always-held.yaml): the bar's handles and contact, and the table's,
    are that task's, in SRDF form. Written to ../../tests/in/dual-arm-always-held.hpp-graph.json."""
    models = os.path.join(HERE, '../../examples/dual-arm-handover/models')
    read = lambda name: open(os.path.join(models, name)).read()
    bar_srdf = '''<robot name="bar">
  <handle name="left_end" clearance="0.05"><position xyz="-0.06 0 0" rpy="0 1.5707963267948966 0"/><link name="base_link"/></handle>
  <handle name="right_end" clearance="0.05"><position xyz="0.06 0 0" rpy="0 1.5707963267948966 0"/><link name="base_link"/></handle>
  <contact name="bottom"><link name="base_link"/><point>-0.1 -0.015 -0.015 -0.1 0.015 -0.015 0.1 0.015 -0.015 0.1 -0.015 -0.015</point><shape>4 0 1 2 3</shape></contact>
</robot>'''
    table_srdf = '''<robot name="table"><contact name="top"><link name="base_link"/><point>0.25 -0.8 0 0.25 0.8 0 0.85 0.8 0 0.85 -0.8 0</point><shape>4 0 1 2 3</shape></contact></robot>'''
    d = Device('dual-arm-always-held')
    for name, y in (('left_arm', 0.45), ('right_arm', -0.45)):
        loadModelFromString(d, 0, name, 'anchor', read('ur5.urdf'), read('ur5.srdf'), se3((0, y, 0)))
    loadModelFromString(d, 0, 'bar', 'freeflyer', read('bar.urdf'), bar_srdf, se3())
    loadModelFromString(d, 0, 'table', 'anchor', read('table.urdf'), table_srdf, se3())
    p = Problem(d); g = Graph('graph', d, p); f = ConstraintGraphFactory(g)
    f.setGrippers(['left_arm/gripper', 'right_arm/gripper'])
    f.environmentContacts(['table/top'])
    f.setObjects(['bar'], [['bar/left_end', 'bar/right_end']], [['bar/bottom']])
    # The robot always holds the bar: the vector where both grippers are empty is refused.
    f.setRules([Rule(['left_arm/gripper', 'right_arm/gripper'], ['^$', '^$'], False),
                Rule(['.*'], ['.*'], True)])
    f.generate()
    return report('dual-arm-always-held', g,
                  os.path.join(HERE, '../../tests/in/dual-arm-always-held.hpp-graph.json'))


if __name__ == "__main__":
    for build in (ur3_spheres, baxter, pr2, construction, dual_arm_always_held):
        build()
