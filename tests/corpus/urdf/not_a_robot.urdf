<!-- expect: expected <robot> -->
<model name="t"><link name="base"/></model>
