<robot name="x"><link name="only"/></robot>
